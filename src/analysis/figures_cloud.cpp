// The cloud around the intruder (ensemble_cloud.csv, docs/design/cloud.md): maps over (x, r) of
// the packing fraction and the granular temperature, and profiles along the force axis of the
// packing fraction and the axial velocity ahead of and behind the intruder, one figure each per
// run that sampled the cloud.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "figure_script.hpp"
#include "intrudermd/base/errors.hpp"

namespace imd::analysis::figure {

namespace fs = std::filesystem;

namespace {

// One method's cells of ensemble_cloud.csv: per named column, the values in file order.
struct CloudTable {
  std::string method;  // "gaussian" where the run has it, else "bins"
  std::map<std::string, std::vector<double>> column;
  std::size_t rows = 0;
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> f(1);
  for (const char c : line) {
    if (c == ',')
      f.emplace_back();
    else
      f.back().push_back(c);
  }
  return f;
}

CloudTable read_cloud(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  if (!in || !std::getline(in, line)) throw InputError(path + ": cannot read, or empty");
  const std::vector<std::string> header = split(line);
  if (header.empty() || header[0] != "method")
    throw InputError(path + ":1: expected the header method,x,r,...");
  std::map<std::string, std::vector<std::vector<std::string>>> by_method;
  std::size_t lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    std::vector<std::string> f = split(line);
    if (f.size() != header.size())
      throw InputError(path + ":" + std::to_string(lineno) + ": " + std::to_string(f.size()) +
                       " fields, header has " + std::to_string(header.size()));
    by_method[f[0]].push_back(std::move(f));
  }
  CloudTable t;
  t.method = by_method.count("gaussian") ? "gaussian" : "bins";
  const auto& rows = by_method[t.method];
  if (rows.empty()) throw InputError(path + ": no cells");
  t.rows = rows.size();
  for (std::size_t c = 1; c < header.size(); ++c)
    for (const auto& f : rows) {
      char* end = nullptr;
      const double v = f[c].empty() ? kNaN : std::strtod(f[c].c_str(), &end);
      if (!f[c].empty() && end != f[c].c_str() + f[c].size())
        throw InputError(path + ": column " + header[c] + ": '" + f[c] + "' is not a number");
      t.column[header[c]].push_back(v);
    }
  for (const char* need : {"x", "r", "phi", "phi_se", "T", "u_x", "u_x_se"})
    if (!t.column.count(need)) throw InputError(path + ": no column " + need);
  return t;
}

// The map: x r phi T, one gnuplot block per x (pm3d's scan order).
std::string map_table(const std::string& source, const CloudTable& t) {
  std::ostringstream o;
  o << "# " << source << " (" << t.method << "): x r phi T\n";
  const auto &x = t.column.at("x"), &r = t.column.at("r"), &phi = t.column.at("phi"), &T = t.column.at("T");
  for (std::size_t k = 0; k < t.rows; ++k) {
    if (k > 0 && x[k] != x[k - 1]) o << '\n';
    o << num(x[k]) << ' ' << num(r[k]) << ' ' << num(phi[k]) << ' ' << num(T[k]) << '\n';
  }
  return o.str();
}

// The axial profile: the cells nearest the axis (smallest r), x phi phi_se u_x u_x_se.
std::string profile_table(const std::string& source, const CloudTable& t) {
  const auto& r = t.column.at("r");
  const double r0 = *std::min_element(r.begin(), r.end());
  std::ostringstream o;
  o << "# " << source << " (" << t.method << "), cells at r = " << num(r0)
    << " (nearest the axis): x phi phi_se u_x u_x_se\n";
  for (std::size_t k = 0; k < t.rows; ++k)
    if (r[k] == r0)
      o << num(t.column.at("x")[k]) << ' ' << num(t.column.at("phi")[k]) << ' '
        << num(t.column.at("phi_se")[k]) << ' ' << num(t.column.at("u_x")[k]) << ' '
        << num(t.column.at("u_x_se")[k]) << '\n';
  return o.str();
}

// The maps' shape: the cells' true aspect (r against x at one scale) where it is 1/4 or more;
// a longer domain (the whole length of a paper-sized box is 70 against a radius of 7.5) has its
// r axis stretched to 1/4 of its length, and the label says by how much, so that the map and its
// colour bar keep a readable height.
std::string map_shape(const CloudTable& t) {
  const auto &x = t.column.at("x"), &r = t.column.at("r");
  const auto [xlo, xhi] = std::minmax_element(x.begin(), x.end());
  const double length = *xhi - *xlo, radius = *std::max_element(r.begin(), r.end());
  constexpr double kLeast = 0.25;
  if (!(length > 0.0) || !(radius > 0.0) || radius / length >= kLeast)
    return "set size ratio -1\nset ylabel 'r  (R_1)'\n";
  char b[160];
  std::snprintf(b, sizeof b, "set size ratio %g\nset ylabel 'r  (R_1, stretched %.3g×)'\n", kLeast,
                kLeast * length / radius);
  return b;
}

}  // namespace

void fig_cloud(Writer& w, const std::vector<RunData>& runs) {
  std::vector<std::pair<std::string, Box>> items;
  std::vector<const RunData*> with;
  for (const RunData& r : runs)
    if (!r.cloud.empty()) {
      with.push_back(&r);
      items.push_back({"cloud_phi" + phi_tag(r.phi) + "_k" + tag(r.k) + "_F" + tag(r.force), r.box});
    }
  const std::vector<std::string> names = file_names(items);
  for (std::size_t i = 0; i < with.size(); ++i) {
    const RunData& r = *with[i];
    const CloudTable t = read_cloud(r.cloud);
    const std::string source = r.dir + "/" + fs::path(r.cloud).filename().string();
    const std::string title = "φ = " + phi_tag(r.phi) + ", k = " + tag(r.k) + ", F = " + tag(r.force) +
                              box_title(r.box) + ", " + std::to_string(r.seeds) + " seeds (" + t.method + ")";
    Figure map;
    map.name = names[i] + "_map";
    map.caption = "the cloud in the intruder's frame: packing fraction and granular temperature over (x, r)";
    w.table(map, map.name + ".dat", map_table(source, t));
    std::ostringstream gm;
    gm << "set multiplot layout 2,1 title " << quoted(title) << "\nset view map\n"
       << map_shape(t) << "set xlabel 'x - x_{int}  (R_1, + ahead)'\nset pm3d corners2color c1\n"
       << "set title 'packing fraction φ'\nsplot " << quoted(map.name + ".dat") << " u 1:2:3 w pm3d notitle\n"
       << "set title 'granular temperature T  (u / k_B)'\nsplot " << quoted(map.name + ".dat")
       << " u 1:2:4 w pm3d notitle\nunset multiplot\n";
    w.script(map, gm.str(), {1000, 900});

    Figure prof;
    prof.name = names[i] + "_axis";
    prof.caption =
        "the cloud along the force axis: packing fraction and axial velocity ahead of and behind the "
        "intruder (mean and s.e. over seeds)";
    w.table(prof, prof.name + ".dat", profile_table(source, t));
    std::ostringstream gp;
    gp << "set multiplot layout 2,1 title " << quoted(title) << "\nset xlabel 'x - x_{int}  (R_1, + ahead)'\n"
       << "set arrow 1 from 0, graph 0 to 0, graph 1 nohead dt 2 lc rgb '#888888'\n"
       << "set ylabel 'φ'\nplot " << quoted(prof.name + ".dat")
       << " u 1:2:3 w yerrorlines pt 7 ps 0.6 lc rgb '#1f77b4' t 'packing fraction nearest the axis'\n"
       << "set ylabel 'u_x  (grains'' COM frame)'\nplot " << quoted(prof.name + ".dat")
       << " u 1:4:5 w yerrorlines pt 7 ps 0.6 lc rgb '#d62728' t 'axial grain velocity nearest the axis'\n"
       << "unset multiplot\n";
    w.script(prof, gp.str(), {1000, 800});
  }
}

}  // namespace imd::analysis::figure

#include "intrudermd/state_file.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include "intrudermd/errors.hpp"
#include "intrudermd/observables.hpp"

namespace imd {

namespace {

constexpr const char* kProperties =
    "id:I:1:species:S:1:pos:R:3:velo:R:3:omega:R:3:image:I:3";

std::string lattice(const Box& b) {
  char s[256];
  std::snprintf(s, sizeof s, "%.17g 0 0 0 %.17g 0 0 0 %.17g", b.L[0], b.L[1], b.L[2]);
  return s;
}

// Splits the comment line into key=value pairs (values may be double-quoted).
std::map<std::string, std::string> parse_header(const std::string& line) {
  std::map<std::string, std::string> kv;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && line[i] == ' ') ++i;
    const std::size_t eq = line.find('=', i);
    if (eq == std::string::npos) break;
    const std::string key = line.substr(i, eq - i);
    std::string value;
    i = eq + 1;
    if (i < line.size() && line[i] == '"') {
      const std::size_t end = line.find('"', i + 1);
      value = line.substr(i + 1, end - i - 1);
      i = end == std::string::npos ? line.size() : end + 1;
    } else {
      const std::size_t end = line.find(' ', i);
      value = line.substr(i, end - i);
      i = end == std::string::npos ? line.size() : end;
    }
    kv[key] = value;
  }
  return kv;
}

}  // namespace

// A temporary name of this writer alone: the tasks of one seed at different forces (a job array
// runs them at once, on one node or several sharing a file system) write the same prepared state
// into the shared cache, and with one common temporary name they truncate each other's file and
// one rename finds nothing to rename.
namespace {
std::string private_temporary(const std::string& path) {
  char host[256] = "host";
  ::gethostname(host, sizeof host - 1);
  std::ostringstream o;
  o << path << ".tmp." << host << "." << ::getpid() << "." << std::this_thread::get_id();
  return o.str();
}
}  // namespace

void write_state(const std::string& path, const System& sys, const StateInfo& info) {
  const std::string tmp = private_temporary(path);
  {
    std::FILE* f = std::fopen(tmp.c_str(), "w");
    if (!f) throw InputError(path + ": cannot write the state file");
    const Grains& g = sys.grains;
    const std::size_t n = g.size() + (sys.intruder.present ? 1 : 0);
    std::fprintf(f, "%zu\nLattice=\"%s\" Properties=%s pbc=\"T T T\"", n, lattice(sys.box).c_str(),
                 kProperties);
    for (const auto& [k, v] : info) std::fprintf(f, " %s=\"%s\"", k.c_str(), v.c_str());
    std::fprintf(f, "\n");
    for (std::size_t i = 0; i < g.size(); ++i) {
      // Between list builds a grain may stand just outside the box (drift() does not wrap): the
      // file has it wrapped, with its image count to match.
      double r[3] = {g.x[i], g.y[i], g.z[i]};
      std::int32_t im[3] = {g.ix[i], g.iy[i], g.iz[i]};
      for (int a = 0; a < 3; ++a) im[a] += sys.box.wrap(r[a], a);
      std::fprintf(f, "%u G %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %d %d %d\n", g.id[i],
                   r[0], r[1], r[2], g.vx[i], g.vy[i], g.vz[i], g.wx[i], g.wy[i], g.wz[i],
                   im[0], im[1], im[2]);
    }
    if (sys.intruder.present) {
      const Intruder& in = sys.intruder;
      std::fprintf(f, "%u I %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %lld %lld %lld\n",
                   in.id, in.x[0], in.x[1], in.x[2], in.v[0], in.v[1], in.v[2], in.w[0], in.w[1],
                   in.w[2], static_cast<long long>(in.image[0]), static_cast<long long>(in.image[1]),
                   static_cast<long long>(in.image[2]));
    }
    if (std::fflush(f) != 0 || std::ferror(f)) {
      std::fclose(f);
      std::remove(tmp.c_str());
      throw InputError(path + ": write failed (disk full?)");
    }
    std::fclose(f);
  }
  std::filesystem::rename(tmp, path);
}

StateInfo read_state(const std::string& path, System& sys) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the state file");
  std::string line;
  std::size_t n = 0;
  if (!std::getline(in, line) || std::sscanf(line.c_str(), "%zu", &n) != 1 || n == 0)
    throw InputError(path + ":1: expected the particle count");
  std::getline(in, line);
  auto header = parse_header(line);
  if (header["Properties"] != kProperties)
    throw InputError(path + ":2: Properties must be " + std::string(kProperties) + " (got '" +
                     header["Properties"] + "')");
  double L[9];
  if (std::sscanf(header["Lattice"].c_str(), "%lf %lf %lf %lf %lf %lf %lf %lf %lf", &L[0], &L[1],
                  &L[2], &L[3], &L[4], &L[5], &L[6], &L[7], &L[8]) != 9)
    throw InputError(path + ":2: Lattice must hold 9 numbers");
  for (int a = 0; a < 3; ++a)
    if (std::abs(L[4 * a] - sys.box.L[a]) > 1e-9 * sys.box.L[a])
      throw InputError(path + ":2: box edge " + std::to_string(a) + " is " +
                       std::to_string(L[4 * a]) + ", the scene has " + std::to_string(sys.box.L[a]));
  const std::size_t grains = n - (sys.intruder.present ? 1 : 0);
  Grains& g = sys.grains;
  const double mass = g.mass, inertia = g.inertia;
  g.resize(grains);
  g.mass = mass;
  g.inertia = inertia;
  std::size_t gi = 0;
  bool seen_intruder = false;
  for (std::size_t row = 0; row < n; ++row) {
    if (!std::getline(in, line))
      throw InputError(path + ": ends after " + std::to_string(row) + " of " + std::to_string(n) + " particles");
    unsigned id;
    char species;
    double v[9];
    long long im[3];
    if (std::sscanf(line.c_str(), "%u %c %lf %lf %lf %lf %lf %lf %lf %lf %lf %lld %lld %lld", &id,
                    &species, &v[0], &v[1], &v[2], &v[3], &v[4], &v[5], &v[6], &v[7], &v[8], &im[0],
                    &im[1], &im[2]) != 14)
      throw InputError(path + ":" + std::to_string(row + 3) + ": expected 14 columns (" + kProperties + ")");
    for (int a = 0; a < 3; ++a)
      if (!(v[a] >= 0.0 && v[a] < sys.box.L[a]))
        throw InputError(path + ":" + std::to_string(row + 3) + ": position outside the box");
    if (species == 'I') {
      if (!sys.intruder.present || seen_intruder)
        throw InputError(path + ":" + std::to_string(row + 3) + ": unexpected intruder (the scene has " +
                         std::string(sys.intruder.present ? "one" : "none") + ")");
      seen_intruder = true;
      Intruder& it = sys.intruder;
      it.id = id;
      it.x = {v[0], v[1], v[2]};
      it.v = {v[3], v[4], v[5]};
      it.w = {v[6], v[7], v[8]};
      it.image = {im[0], im[1], im[2]};
    } else if (species == 'G') {
      if (gi >= grains) throw InputError(path + ": more grains than the count allows");
      g.id[gi] = id;
      g.x[gi] = v[0], g.y[gi] = v[1], g.z[gi] = v[2];
      g.vx[gi] = v[3], g.vy[gi] = v[4], g.vz[gi] = v[5];
      g.wx[gi] = v[6], g.wy[gi] = v[7], g.wz[gi] = v[8];
      g.ix[gi] = static_cast<std::int32_t>(im[0]);
      g.iy[gi] = static_cast<std::int32_t>(im[1]);
      g.iz[gi] = static_cast<std::int32_t>(im[2]);
      ++gi;
    } else {
      throw InputError(path + ":" + std::to_string(row + 3) + ": species must be G or I");
    }
  }
  if (sys.intruder.present && !seen_intruder) throw InputError(path + ": the scene has an intruder, the file none");
  std::vector<char> seen(grains, 0);
  for (std::size_t i = 0; i < grains; ++i) {
    if (g.id[i] >= grains || seen[g.id[i]])
      throw InputError(path + ": grain ids must be 0.." + std::to_string(grains - 1) + ", each once");
    seen[g.id[i]] = 1;
  }
  const double gap = min_core_gap(sys);
  if (!(gap > 0.0))
    throw InputError(path + ": particles overlap their cores (smallest gap " + std::to_string(gap) + ")");
  StateInfo info;
  for (auto& [k, v] : header)
    if (k != "Lattice" && k != "Properties" && k != "pbc") info[k] = v;
  return info;
}

}  // namespace imd

#include "intrudermd/analysis/cloud_table.hpp"

#include <cmath>
#include <utility>

#include "intrudermd/base/errors.hpp"
#include "intrudermd/io/output_file.hpp"

namespace imd {

namespace {

constexpr int kFields = 15;
constexpr const char* kFieldNames[kFields] = {
    "grains",   "n",        "phi",      "u_x",      "u_r",      "T",        "contact_fraction", "s_xx_kin",
    "s_rr_kin", "s_tt_kin", "s_xr_kin", "s_xx_con", "s_rr_con", "s_tt_con", "s_xr_con"};

std::array<double, kFields> field_values(const CloudCell& c) {
  return {c.grains, c.n,      c.phi,    c.ux,     c.ur,     c.T,      c.touching, c.kin[0],
          c.kin[1], c.kin[2], c.kin[3], c.con[0], c.con[1], c.con[2], c.con[3]};
}

// Mean and standard error of the finite values (unknown: NaN; one value: no error).
std::pair<double, double> mean_se(const std::vector<double>& x) {
  if (x.empty()) return {NAN, NAN};
  double mean = 0.0;
  for (const double v : x) mean += v;
  mean /= x.size();
  if (x.size() < 2) return {mean, NAN};
  double ss = 0.0;
  for (const double v : x) ss += (v - mean) * (v - mean);
  return {mean, std::sqrt(ss / (x.size() - 1) / x.size())};
}

// A number, or an empty field where it is unknown.
std::string number(double v) { return std::isfinite(v) ? format_text("%.9g", v) : std::string(); }

}  // namespace

CloudGrid cloud_grid(const Scene& s) {
  return CloudGrid::make(s.cloud_behind, s.cloud_ahead, s.cloud_radius, s.cloud_dx, s.cloud_dr,
                         s.cloud_width);
}

CloudSums cloud_sums(const Scene& s, const CloudRecord& r) {
  CloudSums sums(cloud_grid(s));
  if (r.sum.size() != sums.sum.size())
    throw InputError(s.source + ": a seed's cloud sums (" + std::to_string(r.sum.size()) +
                     " numbers) do not fit the grid of its [cloud] keys (" + std::to_string(sums.sum.size()) +
                     ")");
  sums.sum = r.sum;
  sums.samples = r.samples;
  return sums;
}

std::string cloud_seed_csv(const Scene& s, const CloudSums& sums) {
  std::string text = "method,x,r,samples";
  for (const char* f : kFieldNames) text += std::string(",") + f;
  text += "\n";
  const CloudGrid& g = sums.grid;
  for (int m = 0; m < g.methods(); ++m)
    for (int i = 0; i < g.nx; ++i)
      for (int j = 0; j < g.nr; ++j) {
        const CloudCell c = cloud_cell(sums, static_cast<CloudMethod>(m), i, j, s.mass, s.core);
        text += format_text("%s,%.9g,%.9g,%lld", cloud_method_name(static_cast<CloudMethod>(m)), c.x, c.r,
                            static_cast<long long>(sums.samples));
        for (const double v : field_values(c)) {
          text += ',';
          text += number(v);
        }
        text += "\n";
      }
  return text;
}

std::string cloud_ensemble_csv(const Scene& s, const std::vector<CloudSums>& seeds) {
  std::string text = "method,x,r,seeds";
  for (const char* f : kFieldNames) text += std::string(",") + f + "," + f + "_se";
  text += "\n";
  const CloudGrid g = cloud_grid(s);
  for (int m = 0; m < g.methods(); ++m)
    for (int i = 0; i < g.nx; ++i)
      for (int j = 0; j < g.nr; ++j) {
        // Each field over the seeds that know it (a mean of an empty cell is unknown).
        std::array<std::vector<double>, kFields> values;
        for (const CloudSums& seed : seeds) {
          const auto v = field_values(cloud_cell(seed, static_cast<CloudMethod>(m), i, j, s.mass, s.core));
          for (int f = 0; f < kFields; ++f)
            if (std::isfinite(v[f])) values[f].push_back(v[f]);
        }
        text += format_text("%s,%.9g,%.9g,%zu", cloud_method_name(static_cast<CloudMethod>(m)), g.x_centre(i),
                            g.r_centre(j), values[1].size());
        for (int f = 0; f < kFields; ++f) {
          const auto [mean, se] = mean_se(values[f]);
          // Appended piece by piece: "," + std::string trips GCC 12's -Wrestrict (GCC bug 105329).
          text += ',';
          text += number(mean);
          text += ',';
          text += number(se);
        }
        text += "\n";
      }
  return text;
}

}  // namespace imd

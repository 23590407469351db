#include "intrudermd/ensemble/structure_ensemble.hpp"

#include <gsl/gsl_statistics_double.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "intrudermd/base/errors.hpp"
#include "intrudermd/io/output_file.hpp"
#include "intrudermd/protocol/protocol.hpp"

namespace imd {

namespace {

// A per-seed structure file: its column names, and per row the time as written and the numbers.
struct Table {
  std::vector<std::string> columns;
  std::vector<std::string> t;
  std::vector<std::vector<double>> values;  // values[row][column - 1]
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  std::string field;
  while (std::getline(in, field, ',')) out.push_back(field);
  return out;
}

Table read_table(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError(path + ": cannot open the seed's structure file to merge it");
  Table tab;
  std::string line;
  if (!std::getline(in, line)) throw IoError(path + ": empty (no header line)");
  tab.columns = split(line);
  for (std::size_t n = 2; std::getline(in, line); ++n) {
    const std::vector<std::string> f = split(line);
    if (f.size() != tab.columns.size())
      throw IoError(path + ":" + std::to_string(n) + ": " + std::to_string(f.size()) +
                    " fields, the header has " + std::to_string(tab.columns.size()));
    tab.t.push_back(f[0]);
    std::vector<double> row;
    for (std::size_t c = 1; c < f.size(); ++c) row.push_back(std::strtod(f[c].c_str(), nullptr));
    tab.values.push_back(std::move(row));
  }
  return tab;
}

// A standard error in a CSV field: empty when unknown (one seed).
std::string mean_and_error(const std::vector<double>& x) {
  const double mean = gsl_stats_mean(x.data(), 1, x.size());
  if (x.size() < 2) return format_text("%.9g,", mean);
  const double se = gsl_stats_sd_m(x.data(), 1, x.size(), mean) / std::sqrt(static_cast<double>(x.size()));
  return format_text("%.9g,%.4g", mean, se);
}

void merge(const std::string& dir, const std::vector<SeedResult>& results, const std::string& suffix,
           const std::string& out) {
  std::vector<Table> seeds;
  seeds.reserve(results.size());
  for (const SeedResult& r : results) seeds.push_back(read_table(seed_path(dir, r.index, suffix)));
  std::size_t rows = seeds.front().t.size();
  for (const Table& tab : seeds) {
    rows = std::min(rows, tab.t.size());
    if (tab.columns != seeds.front().columns)
      throw IoError(seed_path(dir, results[&tab - seeds.data()].index, suffix) +
                    ": its columns differ from those of the run's other seeds");
  }
  std::string text = "t";
  for (std::size_t c = 1; c < seeds.front().columns.size(); ++c) {
    const std::string& name = seeds.front().columns[c];
    text.append(",").append(name).append(",").append(name).append("_se");
  }
  text += ",seeds\n";
  for (std::size_t k = 0; k < rows; ++k) {
    text += seeds.front().t[k];
    for (std::size_t c = 0; c + 1 < seeds.front().columns.size(); ++c) {
      std::vector<double> x;
      for (const Table& tab : seeds) {
        if (tab.t[k] != seeds.front().t[k])
          throw IoError(seed_path(dir, results[&tab - seeds.data()].index, suffix) + ": its row " +
                        std::to_string(k + 1) + " is at t = " + tab.t[k] +
                        ", the first seed's at t = " + seeds.front().t[k]);
        x.push_back(tab.values[k][c]);
      }
      text.append(",").append(mean_and_error(x));
    }
    text += format_text(",%zu\n", seeds.size());
  }
  write_file_atomically((std::filesystem::path(dir) / out).string(), text);
}

}  // namespace

void write_structure_ensemble(const Scene& s, const std::string& dir,
                              const std::vector<SeedResult>& results) {
  if (results.empty()) return;
  if (s.msd_interval > 0.0) merge(dir, results, "_msd.csv", "msd_ensemble.csv");
  if (s.crystal_interval > 0.0) merge(dir, results, "_crystal.csv", "crystal_ensemble.csv");
}

void add_structure_file_notes(Json& notes, const Scene& s, const std::vector<SeedResult>& results) {
  const Json ensemble = {
      {"rows", "one per sample time that every seed has"},
      {"statistics", "mean and standard error (column_se) over the seeds (empty for one seed)"},
      {"seeds", results.size()}};
  if (s.msd_interval > 0.0) {
    notes["seed_NNN_msd.csv"] = {
        {"rows",
         "per seed, structure.msd_per_decade log-spaced times per decade from one time step up to "
         "structure.msd_interval, then every structure.msd_interval, written as the run goes"},
        {"frame",
         "dr: each grain's unwrapped displacement since t = 0 minus the grains' centre of mass's, so the "
         "drift of the whole packing is removed"},
        {"msd, msd_x", "<|dr|^2> and <dx^2> over the grains (x along the force)"},
        {"alpha2", "3 <|dr|^4> / (5 <|dr|^2>^2) - 1, the non-Gaussian parameter"},
        {"F_s", "<sin(k |dr|) / (k |dr|)>, the self-intermediate scattering function at k = 2 pi / R1"},
        {"msd_interval", s.msd_interval},
        {"msd_per_decade", s.msd_per_decade}};
    notes["msd_ensemble.csv"] = ensemble;
  }
  if (s.crystal_interval > 0.0) {
    notes["seed_NNN_crystal.csv"] = {
        {"rows", "per seed, one every structure.crystal_interval from t = 0, written as the run goes"},
        {"q6", "Steinhardt's global Q6 over the bonds shorter than 1.3 R1 (fcc 0.5745, liquid ~ 0)"},
        {"solid_fraction",
         "ten Wolde's criterion: the share of grains with at least 7 bonds whose normalised q6 . q6* > 0.7"},
        {"neighbours", "mean number of grains within 1.3 R1"},
        {"crystal_interval", s.crystal_interval}};
    notes["crystal_ensemble.csv"] = ensemble;
  }
}

}  // namespace imd

#pragma once
// Internal to src/analysis: what `analyze` computes over a set of run directories, as plain data
// (analyze.cpp), and the two writers that show it, Markdown (analysis_markdown.cpp) and JSON
// (analysis_json.cpp). The writers compute nothing but table layout.
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "intrudermd/analysis/analysis.hpp"
#include "intrudermd/io/json_file.hpp"
#include "intrudermd/analysis/seed_stats.hpp"
#include "intrudermd/analysis/structure_summary.hpp"

namespace imd::analysis::detail {

// One run's own analysis: the steady state of V(t), the transverse motion (regression and
// bootstrap over seeds), the local exponents of d_rms, the grains' velocity distribution, the
// structure tables where the run has them.
struct RunAnalysis {
  const RunData* run = nullptr;
  SteadyState steady;
  Motion motion;
  BootstrapExponent bootstrap;
  std::vector<LocalExponent> local_exponents;
  VelocityDistribution velocity;
  StructureSummary structure;
};

// One force of a box family: its run in each length (null where the length lacks it) and the
// difference of V_s between the longest and the shortest box that have it, in their combined se.
struct BoxForceRow {
  double F = kNaN;
  std::vector<const RunData*> at_length;
  double z = kNaN;
};
// A box family with its rows, and the force intervals of consecutive forces that two or more of
// its lengths share (their local slopes side by side), in force order.
struct BoxComparison {
  const BoxFamily* family = nullptr;
  std::vector<BoxForceRow> rows;
  std::vector<std::pair<double, double>> shared_spans;
};

// Everything `analyze` reports. The groups, families and seed statistics point into the runs and
// into each other, so the results move but do not copy.
struct AnalysisResults {
  std::vector<RunData> runs;
  std::vector<RunAnalysis> per_run;  // in the order of runs
  std::vector<ForceGroup> groups;    // all of them; the reports show those of 2 or more forces
  std::vector<BoxFamily> families;
  std::vector<BoxComparison> box_comparisons;  // one per family, same order
  std::vector<DivergenceSet> divergence;
  std::vector<TemperatureGroup> temperature;
  SeedAnalysis seeds;

  AnalysisResults() = default;
  AnalysisResults(AnalysisResults&&) = default;
  AnalysisResults& operator=(AnalysisResults&&) = default;
  AnalysisResults(const AnalysisResults&) = delete;
  AnalysisResults& operator=(const AnalysisResults&) = delete;
};

// Reads the runs of `args` (expand_run_dirs) and computes every result; phi_J: the fixed phi_J of
// the divergence fit.
AnalysisResults compute_analysis(const std::vector<std::string>& args, double phi_J);
void write_analysis_markdown(const AnalysisResults& r, std::FILE* md);
// The structure table (structure_markdown.cpp); nothing when no run has a structure table.
void write_structure_markdown(const AnalysisResults& r, std::FILE* md);
Json analysis_json(const AnalysisResults& r);

}  // namespace imd::analysis::detail

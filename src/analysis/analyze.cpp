// The `analyze` command: run or sweep directories -> the results (computed here), a Markdown
// report on stdout (analysis_markdown.cpp) and analysis.json (analysis_json.cpp).
#include <algorithm>
#include <cmath>

#include "analysis_results.hpp"
#include "intrudermd/analysis/analysis.hpp"
#include "intrudermd/base/errors.hpp"
#include "intrudermd/analysis/seed_stats.hpp"

namespace imd::analysis {

namespace detail {

namespace {

RunAnalysis analyse_run(const RunData& r) {
  RunAnalysis a;
  a.run = &r;
  a.steady = detect_steady_state(r.t, r.V);
  a.motion = classify_transverse(r.t, r.d);
  a.bootstrap = bootstrap_late_exponent(r.t, r.seed_r2);
  a.local_exponents = local_exponents(r.t, r.d);
  std::vector<Velocities> states;
  for (const auto& f : r.final_states) states.push_back(read_grain_velocities(f));
  a.velocity = velocity_distribution(states);
  a.structure = structure_summary(r.dir);
  return a;
}

// The run of a length at force F (the first, if its box was swept twice), or null.
const RunData* at_force(const BoxLength& l, double F) {
  for (auto* r : l.group->runs)
    if (std::fabs(r->force - F) <= 1e-9 * std::max(std::fabs(F), std::fabs(r->force))) return r;
  return nullptr;
}

BoxComparison compare_lengths(const BoxFamily& f) {
  BoxComparison c;
  c.family = &f;
  for (double F : f.forces) {
    BoxForceRow row;
    row.F = F;
    const RunData *shortest = nullptr, *longest = nullptr;
    for (const auto& l : f.lengths) {
      const RunData* r = at_force(l, F);
      row.at_length.push_back(r);
      if (!r) continue;
      if (!shortest) shortest = r;
      longest = r;
    }
    // f.forces holds the forces present in two or more lengths: both ends exist.
    row.z = (longest->V_s - shortest->V_s) / std::hypot(longest->V_s_se, shortest->V_s_se);
    c.rows.push_back(std::move(row));
  }
  std::vector<std::pair<double, double>> spans;
  for (const auto& l : f.lengths)
    for (const auto& sl : l.slopes) spans.push_back({sl.F_lo, sl.F_hi});
  std::sort(spans.begin(), spans.end());
  for (std::size_t i = 0; i < spans.size();) {
    std::size_t j = i;
    while (j < spans.size() && spans[j] == spans[i]) ++j;
    if (j - i >= 2) c.shared_spans.push_back(spans[i]);
    i = j;
  }
  return c;
}

}  // namespace

AnalysisResults compute_analysis(const std::vector<std::string>& args, double phi_J) {
  if (args.empty()) throw InputError("analyze: no run directories given");
  AnalysisResults r;
  for (const auto& d : expand_run_dirs(args)) r.runs.push_back(read_run(d));
  r.runs = pooled_runs(std::move(r.runs));
  for (const RunData& run : r.runs) r.per_run.push_back(analyse_run(run));
  r.groups = force_groups(r.runs);
  for (ForceGroup& g : r.groups) resample_group_fits(g);
  r.families = box_families(r.groups);
  for (const BoxFamily& f : r.families) r.box_comparisons.push_back(compare_lengths(f));
  r.divergence = divergence_sets(r.groups, phi_J);
  r.temperature = temperature_groups(r.runs);
  r.seeds = seed_analysis(r.runs, r.groups, r.divergence);
  return r;
}

}  // namespace detail

std::string analyze(const std::vector<std::string>& args, const AnalyzeOptions& o, std::FILE* md) {
  const detail::AnalysisResults r = detail::compute_analysis(args, o.phi_J);
  detail::write_analysis_markdown(r, md);
  const Json js = detail::analysis_json(r);
  if (!o.out.empty()) write_json_file(o.out, js);
  return json_text(js);
}

}  // namespace imd::analysis

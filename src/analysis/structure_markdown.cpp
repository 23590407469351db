// The structure table of `analyze`'s Markdown report (analysis_results.hpp): per run with
// msd_ensemble.csv or crystal_ensemble.csv, what says fluid, glass or crystal.
#include <cmath>
#include <cstdio>
#include <string>

#include "analysis_results.hpp"

namespace imd::analysis::detail {

namespace {

// "value +- se [lo, hi] tN at t = T"; "-" for a row that is absent.
std::string timed(const TimedEstimate& e) {
  if (!std::isfinite(e.value.value)) return "-";
  char b[192];
  std::snprintf(b, sizeof b, "%.4g +- %.2g [%.4g, %.4g] t%.2g (t = %.4g)", e.value.value, e.value.se,
                e.value.lo, e.value.hi, e.value.dof, e.t);
  return b;
}

std::string exponent(const StructureSummary& s) {
  if (!std::isfinite(s.late_exponent.value)) return "-";
  char b[192];
  std::snprintf(b, sizeof b, "%.3f +- %.2g [%.3f, %.3f] t%.2g (t %.4g to %.4g)", s.late_exponent.value,
                s.late_exponent.se, s.late_exponent.lo, s.late_exponent.hi, s.late_exponent.dof,
                s.exponent_from, s.exponent_to);
  return b;
}

std::string msd_at(const StructureSummary& s, double asked) {
  for (std::size_t i = 0; i < s.msd_asked.size(); ++i)
    if (s.msd_asked[i] == asked) return timed(s.msd_at[i]);
  return "-";
}

}  // namespace

void write_structure_markdown(const AnalysisResults& res, std::FILE* md) {
  bool any = false;
  for (const RunAnalysis& a : res.per_run) any = any || a.structure.msd || a.structure.crystal;
  if (!any) return;
  std::fprintf(md,
               "\n## Structure against time (msd_ensemble.csv, crystal_ensemble.csv; 95%% t intervals over "
               "each row's seeds)\n\nMSD in R1^2 at the rows nearest t = 10, 50, 100, 200; its local "
               "exponent d ln MSD / d ln t between the rows nearest t_end/10 and t_end (1: diffusion, ~0: "
               "a cage; its error takes the two rows as independent, an upper bound); the peak of the "
               "non-Gaussian alpha2 and its time; the solid-like fraction (ten Wolde) at the first and last "
               "rows.\n\n| run | phi | MSD(10) | MSD(50) | MSD(100) | MSD(200) | exponent, last decade | "
               "alpha2 peak | solid fraction, first row | solid fraction, last row |\n"
               "|---|---|---|---|---|---|---|---|---|---|\n");
  for (const RunAnalysis& a : res.per_run) {
    const StructureSummary& s = a.structure;
    if (!s.msd && !s.crystal) continue;
    std::fprintf(md, "| %s | %.4g | %s | %s | %s | %s | %s | %s | %s | %s |\n", a.run->dir.c_str(),
                 a.run->phi, msd_at(s, 10).c_str(), msd_at(s, 50).c_str(), msd_at(s, 100).c_str(),
                 msd_at(s, 200).c_str(), exponent(s).c_str(), timed(s.alpha2_peak).c_str(),
                 timed(s.solid_first).c_str(), timed(s.solid_last).c_str());
  }
}

}  // namespace imd::analysis::detail

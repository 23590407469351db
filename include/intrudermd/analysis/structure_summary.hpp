#pragma once
// What `analyze` reads off a run's structure tables (msd_ensemble.csv, crystal_ensemble.csv;
// docs/design/structure.md): fluid, glass or crystal at a glance.
#include <cstddef>
#include <string>
#include <vector>

#include "intrudermd/analysis/analysis.hpp"

namespace imd::analysis {

// One row's value with its t interval over the row's seeds, and the row's time.
struct TimedEstimate {
  double t = kNaN;
  Estimate value;
};

struct StructureSummary {
  bool msd = false, crystal = false;  // whether each table was there
  // The MSD at the rows nearest t = 10, 50, 100 and 200 (a time past the table's end is left out).
  std::vector<double> msd_asked;
  std::vector<TimedEstimate> msd_at;
  // d ln MSD / d ln t over the last decade, between the rows nearest t_end / 10 and t_end: 1 for
  // diffusion, 2 for free flight, near 0 on a cage's plateau. Its error takes the two rows' errors
  // as independent, an upper bound when the seeds' MSDs at the two times are positively correlated
  // (as displacements since t = 0 are); the interval's t quantile has the fewer rows' seeds.
  Estimate late_exponent;
  double exponent_from = kNaN, exponent_to = kNaN;
  TimedEstimate alpha2_peak;              // the largest alpha2 row (the cage-breaking time of a glass)
  TimedEstimate solid_first, solid_last;  // ten Wolde's solid-like fraction, first and last rows
};

// Reads DIR/msd_ensemble.csv and DIR/crystal_ensemble.csv where present; InputError naming the
// file on a table without its columns or with an MSD that is not positive where a ratio needs it.
StructureSummary structure_summary(const std::string& dir);

}  // namespace imd::analysis

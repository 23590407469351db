#pragma once
// Internal to src/analysis: one field file's grain velocities (seed_NNN_field.csv) in the grains'
// centre-of-mass frame and in the lab frame, for Fig. 1.
#include <array>
#include <string>
#include <vector>

#include "intrudermd/analysis/analysis.hpp"

namespace imd::analysis::figure {

struct FieldGrain {
  double rx = 0.0, ry = 0.0;    // position relative to the intruder
  std::array<double, 3> com{};  // velocity in the grains' COM frame
  std::array<double, 3> lab{};  // velocity in the lab frame
};

// Where the frames come from. Files of this version hold COM-frame velocities, run.json notes the
// lab COM velocity of each (lab = com + that). Files of earlier versions hold lab-frame velocities
// (or name the COM frame in their first line); their COM velocity comes from the seed's final
// state at the same t when it exists, else from the total momentum F t, which the noise leaves
// unchanged on average: the grains drift at (F t - m_int V_s) / (N + m_int), m_int = k^3, with t
// from the file's first line.
enum class FrameSource { noted, final_state, momentum, none };

struct FieldFile {
  std::vector<FieldGrain> grains;
  bool com = false, lab = false;  // whether each frame's velocities are known
  FrameSource source = FrameSource::none;
  double drift = kNaN;  // the grains' lab COM velocity along x at the file's time
};

FieldFile read_field_file(const RunData& r, const std::string& path);

// Within 0.2 pi of +x (the paper's aligned cone).
bool aligned_velocity(const std::array<double, 3>& v);
// The aligned share of the grains in one frame.
double aligned_share(const std::vector<FieldGrain>& g, bool lab);

}  // namespace imd::analysis::figure

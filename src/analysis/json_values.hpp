#pragma once
// Internal to src/analysis: the JSON shape of the values analysis.json repeats (an estimate with
// its interval, a box), so that every section writes them alike. NaN becomes null (json_text).
#include "intrudermd/analysis/analysis.hpp"
#include "intrudermd/io/json_file.hpp"

namespace imd::analysis::detail {

inline Json estimate_json(const Estimate& e) {
  return {{"value", e.value}, {"se", e.se}, {"ci", {e.lo, e.hi}}};
}
inline Json box_json(const Box& b) { return Json::array({b[0], b[1], b[2]}); }

}  // namespace imd::analysis::detail

#pragma once
// Internal to src/analysis: the JSON shape of the values analysis.json repeats (an estimate with
// its interval, a box), so that every section writes them alike. NaN becomes null (json_text).
#include <cmath>

#include "intrudermd/analysis/analysis.hpp"
#include "intrudermd/io/json_file.hpp"

namespace imd::analysis::detail {

// "quantile": "t" with "dof" its degrees of freedom, "normal" (errors taken as known), or null
// where the interval is not value +- quantile se (a percentile interval, a fixed value).
inline Json estimate_json(const Estimate& e) {
  const char* q = std::isnan(e.dof) ? nullptr : std::isinf(e.dof) ? "normal" : "t";
  return {{"value", e.value},
          {"se", e.se},
          {"ci", {e.lo, e.hi}},
          {"quantile", q ? Json(q) : Json(nullptr)},
          {"dof", std::isfinite(e.dof) ? Json(e.dof) : Json(nullptr)}};
}
inline Json box_json(const Box& b) { return Json::array({b[0], b[1], b[2]}); }

}  // namespace imd::analysis::detail

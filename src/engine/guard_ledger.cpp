#include "intrudermd/engine/guard_ledger.hpp"

#include <algorithm>
#include <cmath>

namespace imd {

void size_ledger(const System& sys, GuardLedger& ledger) {
  if (!ledger.sized_for(sys.grains)) ledger.opening.assign(sys.grains.size(), 0.0);
}

void snapshot_intruder(const System& sys, GuardLedger& ledger) {
  if (!sys.intruder.present) return;
  for (int c = 0; c < 3; ++c)
    ledger.intruder[c] = sys.intruder.x[c], ledger.intruder[3 + c] = sys.intruder.f[c];
}

double turnover_of(double grains_most, const System& sys, GuardLedger& ledger) {
  double most = grains_most;
  const Intruder& in = sys.intruder;
  if (in.present) {
    double w = 0.0;
    for (int c = 0; c < 3; ++c)
      w += 0.5 * (ledger.intruder[3 + c] + in.f[c]) * sys.box.min_image(in.x[c] - ledger.intruder[c], c);
    snapshot_intruder(sys, ledger);
    most = std::max(most, std::abs(w));
  }
  return 2.0 * most;
}

void hold_order(const System& sys, GuardLedger& ledger) { ledger.held_id = sys.grains.id; }

void follow_order(const System& sys, GuardLedger& ledger) {
  const Grains& g = sys.grains;
  const std::size_t n = g.size();
  if (ledger.held_id == g.id) return;
  // where[id] = the grain's index in the held order; entry i moves from where[g.id[i]].
  std::uint32_t slots = 0;
  for (std::size_t k = 0; k < n; ++k) slots = std::max(slots, ledger.held_id[k] + 1);
  ledger.where.assign(slots, 0);
  for (std::size_t k = 0; k < n; ++k) ledger.where[ledger.held_id[k]] = static_cast<std::uint32_t>(k);
  ledger.scratch.resize(n);
  for (std::size_t i = 0; i < n; ++i) ledger.scratch[i] = ledger.opening[ledger.where[g.id[i]]];
  ledger.opening.swap(ledger.scratch);
}

}  // namespace imd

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

}  // namespace imd

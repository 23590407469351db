#include "intrudermd/forces/forces.hpp"

#include <cstring>

#include "intrudermd/base/parallel.hpp"
#include "intruder_pairs.hpp"
#include "pair_loop.hpp"

namespace imd {

void ForceBuffers::resize(int nthreads, std::size_t n) {
  if (ffx.size() != n) {
    ffx.assign(n, 0.0);
    ffy.assign(n, 0.0);
    ffz.assign(n, 0.0);
  }
  tally.resize(nthreads);
}

namespace {

// The half-list force loop of one kernel (compute_forces picks it).
template <bool Friction, bool Books, bool Guarded>
ForceTally half_list_forces(System& sys, const NeighbourList& nl, ForceBuffers& buf, int threads,
                            const PrunedList* inner) {
  static_assert(Friction || Books,
                "a frictionless kernel has no books to skip: with_kernel runs it with Books");
  Grains& g = sys.grains;
  const std::size_t n = g.size();
  buf.resize(threads, n);
  constexpr int ncomp = Friction ? (Books ? ForceBuffers::components : 6) : 3;
  double* own[ForceBuffers::components] = {g.fx.data(),    g.fy.data(),    g.fz.data(),
                                           g.tx.data(),    g.ty.data(),    g.tz.data(),
                                           buf.ffx.data(), buf.ffy.data(), buf.ffz.data()};
  const Sinks sinks{own[0], own[1], own[2], own[3], own[4], own[5], own[6], own[7], own[8]};
  // Each thread writes only its own chunk of grains: its rows' pairs (both grains where the
  // partner is its own too) and its imports (the pairs of other threads' rows with a partner in
  // its chunk, for that partner). A list split for another thread count runs on one thread.
  const bool partitioned = threads == 1 || nl.import_threads == threads;
  const int team = partitioned ? threads : 1;
  if (inner && !inner->usable(nl, threads)) inner = nullptr;
  int ran = team;
  on_threads(team, [&](const int t, const int nt) {  // the pair loops are grain_rows'
    if (t == 0 && nt != team) ran = 1;
    ForceTally& tally = buf.tally[t];
    tally = ForceTally{};
    if (nt == team) {
      const Range mine = static_chunk(n, t, nt);
      for (int c = 0; c < ncomp; ++c)
        std::memset(own[c] + mine.begin, 0, (mine.end - mine.begin) * sizeof(double));
      Pairs rows{nl.owner.data(), nl.list.data(), nl.offset[mine.begin], nl.offset[mine.end]};
      Pairs crossing{nl.owner.data(), nl.list.data(), nl.cross_offset[mine.begin], nl.cross_offset[mine.end]};
      Pairs imports{nl.import_owner.data(), nl.import_list.data(), 0, 0};
      if (nt > 1) imports.begin = nl.import_offset[t], imports.end = nl.import_offset[t + 1];
      if (inner) {
        const PrunedList::Part& p = inner->parts[t];
        rows = Pairs{p.owner.data(), p.list.data(), 0, p.plain};
        crossing = Pairs{p.owner.data(), p.list.data(), p.plain, p.crossing};
        imports = Pairs{p.owner.data(), p.list.data(), p.crossing, p.list.size()};
      }
      if (nt == 1) {
        grain_rows<Friction, Books, Guarded, false>(sys, rows, mine, sinks, tally);
        grain_rows<Friction, Books, Guarded, true>(sys, crossing, mine, sinks, tally);
      } else {
        grain_rows<Friction, Books, Guarded, false, true, true>(sys, rows, mine, sinks, tally);
        grain_rows<Friction, Books, Guarded, true, true, true>(sys, crossing, mine, sinks, tally);
        grain_rows<Friction, Books, Guarded, true, false>(sys, imports, mine, sinks, tally, false);
      }
    } else if (t == 0) {  // the runtime gave fewer threads than the list was split for
      for (int c = 0; c < ncomp; ++c) std::memset(own[c], 0, n * sizeof(double));
      grain_rows<Friction, Books, Guarded, true>(
          sys, Pairs{nl.owner.data(), nl.list.data(), 0, nl.list.size()}, Range{0, n}, sinks, tally);
    }
  });
  ForceTally total = combined(buf.tally, ran);
  if (sys.intruder.present)
    intruder_pairs(KernelFlags<Friction, Books, Guarded>::runtime(), sys, nl, buf, total);
  return total;
}

}  // namespace

Kernel kernel_for(const System& sys, bool guarded, bool books) {
  const bool friction = sys.grain_law.mu > 0.0 || (sys.intruder.present && sys.intruder_law.mu > 0.0);
  return Kernel{friction, books, guarded}.normalised();
}

ForceTally compute_forces(System& sys, const NeighbourList& nl, ForceBuffers& buf, int threads, Kernel kernel,
                          const PrunedList* inner) {
  return with_kernel(kernel,
                     [&]<bool Friction, bool Books, bool Guarded>(KernelFlags<Friction, Books, Guarded>) {
                       return half_list_forces<Friction, Books, Guarded>(sys, nl, buf, threads, inner);
                     });
}

double potential_energy(const System& sys, const NeighbourList& nl, int threads) {
  const Grains& g = sys.grains;
  const Box& box = sys.box;
  const ContactLaw& law = sys.grain_law;
  double e = parallel_sum(g.size(), threads, [&](std::size_t i) {
    double s = 0.0;
    nl.for_each_partner(i, [&](std::uint32_t j, std::uint32_t) {
      const double dx = box.min_image(g.x[i] - g.x[j], 0);
      const double dy = box.min_image(g.y[i] - g.y[j], 1);
      const double dz = box.min_image(g.z[i] - g.z[j], 2);
      s += law.potential(std::sqrt(dx * dx + dy * dy + dz * dz));
    });
    return s;
  });
  if (sys.intruder.present) {
    for (const std::uint32_t j : nl.intruder) {
      const double dx = box.min_image(sys.intruder.x[0] - g.x[j], 0);
      const double dy = box.min_image(sys.intruder.x[1] - g.y[j], 1);
      const double dz = box.min_image(sys.intruder.x[2] - g.z[j], 2);
      e += sys.intruder_law.potential(std::sqrt(dx * dx + dy * dy + dz * dz));
    }
  }
  return e;
}

}  // namespace imd

#pragma once
// One trajectory: the system, its neighbour lists and force buffers, the time-step parameters,
// and the energy books. The time loop hands the scene's kernel (friction, books, guard:
// kernel_dispatch.hpp) to the force loops and kicks, whose loops then carry no code the scene
// does not need; the intruder and the noise are runtime tests once a step.
#include <cstdint>
#include <functional>

#include "intrudermd/engine/books_check.hpp"
#include "intrudermd/engine/guard_ledger.hpp"
#include "intrudermd/base/byte_io.hpp"
#include "intrudermd/forces/forces.hpp"
#include "intrudermd/integrate/integrator.hpp"
#include "intrudermd/neighbour/neighbour_list.hpp"
#include "intrudermd/neighbour/pruned_list.hpp"
#include "intrudermd/base/system.hpp"
#include "intrudermd/base/timers.hpp"

namespace imd {

// How the time step protects collisions (docs/model.md, "The step guard": a fast impact goes
// wrong long before a core is crossed).
enum class Guard : int {
  None = 0,   // fixed step; only a core crossing stops the run
  Check = 1,  // fixed step; stops with a diagnosis when a contact is too fast or stiff for dt
  Adapt = 2,  // sub-steps the base step where a contact needs it (noise kicks stay on schedule)
};

struct StepParams {
  double dt = 0.0005;
  Guard guard = Guard::Adapt;
  // A (sub)step h must satisfy h * closing_rate <= gap_fraction (no contact closes more than that
  // fraction of its gap to the core), h * omega <= omega_dt (omega = sqrt(stiffness/m_red)), and
  // no pair outside the shell may cross more than entry_fraction of the shell in one step.
  // Defaults from a scan of head-on impacts (u = 15..200, k = 0, 3, 5, mu = 0.1, 32 entry
  // phases): worst restitution error 0.63%, 9-175 sub-steps an impact; omega_dt = 0.5 gives 3%.
  double gap_fraction = 0.25;
  double omega_dt = 0.25;
  double entry_fraction = 0.5;
  int max_substeps = 4096;
  int n_kick = 200;  // steps between noise kicks
  double xi = 1.0;   // noise strength (0 = no noise)
  double skin = 0.3;
  // Inner skin of the pruned pair list the force loop walks (PrunedList; 0 = the Verlet list
  // itself). Changes no bit of the trajectory, only its cost.
  double prune_skin = 0.025;
  int sort_every = 1;  // re-sort by cell every this many neighbour builds (0 = never)
  // Energy books kept (friction's exact work booked in every kick). Off, a frictional step skips
  // the per-particle frictional forces (three of the force loop's nine accumulators) and the
  // kicks' power sums; the trajectory is the same bits, but books().dissipated stays 0.
  bool books = true;
  std::uint32_t seed = 1;
  int threads = 0;  // 0 = omp_get_max_threads()
};

// Energy books: E(t) - E(0) = work by F + noise input - frictional dissipation, up to the
// conservative forces' integrator error. `dissipated` is minus the exact work friction does in
// the half kicks (integrator.hpp, half_kick).
struct EnergyBooks {
  double initial = 0.0;
  double external_work = 0.0;
  double noise_input = 0.0;
  double dissipated = 0.0;
  // Not a term of the balance: the guard's ledger, the kinetic energy the fastest contact turns
  // over in sub-steps and in plain steps near the guard's limit (those weighted by (rate x dt)^2).
  // Their error is proportional to it, not to dt^2 (books_check.hpp).
  double guarded_turnover = 0.0;
  double residual(double current) const {
    return current - (initial + external_work + noise_input - dissipated);
  }
};

struct Features {
  bool friction = false;
  bool noise = false;
  bool intruder = false;
  bool guard = false;  // guard rates computed in the force loop (Check or Adapt)
  // The energy books kept (StepParams::books): friction's work booked in the force loop and the
  // kicks, and the guard's ledger of the energy its sub-stepped and near-limit steps turn over.
  // Without friction the kernels are the booked ones either way (Kernel::normalised); the ledger
  // is not, and runs only when the books are kept.
  bool books = true;
  Kernel kernel() const { return Kernel{friction, books, guard}; }
};

// The features a system and step parameters switch on: the kernel the time loop runs and its
// runtime tests (noise, intruder).
Features features_of(const System& sys, const StepParams& p);

// Grains as bytes (every per-particle array in storage order), for checkpoints.
void save(ByteWriter& out, const Grains& g);
void load(ByteReader& in, Grains& g);

// What the guard did over a run.
struct GuardStats {
  std::int64_t substeps = 0;       // extra sub-steps taken beyond one per base step
  std::int64_t guarded_steps = 0;  // base steps that were sub-stepped
  int max_substeps = 1;            // most sub-steps in one base step
  double max_rate_dt = 0.0;        // largest (rate x dt) seen: > 1 means the fixed step was unsafe
};

class Simulation {
 public:
  Simulation(System sys, const StepParams& p);

  // Advances `steps` time steps. Throws SimulationError (step, time, particles, numbers) if a
  // pair crosses its core or a position stops being finite; the state is then that of the
  // failing step, for diagnosis.
  void advance(std::int64_t steps);

  // Total energy now: kinetic (both kinds) plus potential from the neighbour list.
  double total_energy();
  double potential_energy();

  System& system() { return sys_; }
  const System& system() const { return sys_; }
  const NeighbourList& neighbours() const { return nl_; }
  const PrunedList& pruned() const { return pruned_; }
  const StepParams& params() const { return p_; }
  Features features() const { return features_; }
  const EnergyBooks& books() const { return books_; }
  const PhaseTimers& timers() const { return timers_; }
  std::int64_t step() const { return step_; }
  double time() const { return time_origin_ + step_ * p_.dt; }
  void set_time_origin(double t0) { time_origin_ = t0; }
  int threads() const { return threads_; }
  const ForceTally& last_tally() const { return tally_; }
  const GuardStats& guard_stats() const { return guard_stats_; }
  // Heap bytes of the particle arrays, the neighbour list and the force buffers (memory.hpp).
  std::size_t heap_bytes() const;
  // The guard's rate now (1/time): the step it allows is 1/rate.
  double guard_rate() const;

  // Checkpoints: the whole trajectory state (the system in its storage order, the neighbour list
  // as last built, the forces of the last evaluation, the books and counters), so that a restored
  // run continues bit-identically. restore() checks that `p` is what the state ran with.
  void save(ByteWriter& out) const;
  static Simulation restore(ByteReader& in, const StepParams& p);

  // Re-reads the features from the system (after switching friction, force or noise on) and
  // recomputes the forces, so that the next step starts consistently.
  void reconfigure(const StepParams& p);

 private:
  Simulation() = default;
  // A step in parts: the opening half kick (unless `kicked`: done by close_and_open), drift,
  // lists and forces; the closing half kick; or the closing kick joined with the next step's
  // opening one (false when the guard then asks for sub-steps, which takes the opening back).
  void open_step(double h, bool kicked);
  // The closing half kick; with `look`, the ledger's: the grains' largest |work| of the step it
  // closes (0 otherwise).
  double close_step(double h, bool look);
  // open_step's opening half kick and drift in one pass (grains with a built list); returns the
  // intruder's x-displacement.
  double kick_and_drift(double h, NeighbourList::Displacement& moved);
  // The next step of this advance() call (no noise kick between) drifts in the same parallel
  // region when the guard's verdict allows it (drifted_, which the next open_step reads); with
  // weight > 0 (a ledger step, advance()) this step's turnover is booked there too.
  bool close_and_open(double h, double& rate_dt, double weight);
  // What follows the joined kicks, from the combined largest speed (every thread of the region
  // computes it alike): the opening kick taken back (the guard takes the next step up), the next
  // step's drift in the same pass, or nothing more (the next step drifts on its own). With the
  // guard sets rate_dt.
  enum class Next { TakeBack, Drift, Open };
  Next next_after_kicks(double vmax2, const Vec3& intruder_v, double& rate_dt) const;
  // The guard's rate for a largest grain speed squared and the intruder's velocity.
  double guard_rate(double vmax2, const Vec3& intruder_v) const;
  double substep(double h);  // returns close_step's look
  // The guard's sub-steps of one base step (Guard::Adapt, a step whose rate x dt is above 1).
  void guarded_step();
  void evaluate_forces(Kernel k);
  // Friction's work booked in this step's kicks (friction with books on).
  bool books_friction() const { return features_.friction && features_.books; }
  // The guard's ledger is kept (every opening kick leaves its terms) with a guard and the books.
  bool ledger_on() const { return features_.guard && features_.books; }
  double* ledger_array() { return ledger_on() ? ledger_.opening.data() : nullptr; }
  void check_tally(std::int64_t step) const;
  void check_rate(double rate_dt) const;  // rate_dt = guard_rate() dt

  System sys_;
  StepParams p_;
  Features features_;
  NeighbourList nl_;
  PrunedList pruned_;  // re-picked from nl_ when its budget is spent (open_step)
  ForceBuffers buf_;
  ForceTally tally_;
  EnergyBooks books_;
  PhaseTimers timers_;
  GuardStats guard_stats_;
  double vmax2_ = 0.0;           // largest grain speed squared after the last kick
  GuardLedger ledger_;           // the guard's ledger: each grain's opening term (guard_ledger.hpp)
  std::vector<PassPart> parts_;  // the threads' results in close_and_open's region
  // The next step's drift done by close_and_open (inside one advance() call only): its
  // displacements and the intruder's x-displacement.
  bool drifted_ = false;
  NeighbourList::Displacement drifted_moved_;
  double drifted_dx_ = 0.0;
  std::int64_t step_ = 0;
  double time_origin_ = 0.0;
  int threads_ = 1;
};

}  // namespace imd

// The kernel's features (kernel_dispatch.hpp): with_kernel runs the template of each runtime
// feature set (six kernels: without friction the books flag is moot), kernel_for reads friction
// from the contact laws in use, and the time loop's runtime features (the intruder, the noise)
// run their code only when the scene has them.
#include <gtest/gtest.h>

#include "intrudermd/forces/forces.hpp"
#include "intrudermd/forces/kernel_dispatch.hpp"
#include "intrudermd/engine/simulation.hpp"
#include "support.hpp"

namespace {

using imd::Kernel;
using imd::KernelFlags;

TEST(KernelDispatch, RunsTheTemplateOfEachFeatureSet) {
  for (const bool friction : {false, true})
    for (const bool books : {false, true})
      for (const bool guarded : {false, true}) {
        SCOPED_TRACE(::testing::Message()
                     << "friction " << friction << ", books " << books << ", guarded " << guarded);
        const Kernel asked{friction, books, guarded};
        const Kernel ran = imd::with_kernel(asked, []<bool F, bool B, bool G>(KernelFlags<F, B, G>) {
          return KernelFlags<F, B, G>::runtime();
        });
        EXPECT_EQ(ran.friction, friction);
        EXPECT_EQ(ran.books, books || !friction) << "a frictionless kernel is the booked one";
        EXPECT_EQ(ran.guarded, guarded);
        EXPECT_EQ(ran, asked.normalised());
      }
}

TEST(KernelDispatch, HandsBackTheCallablesResult) {
  int calls = 0;
  const double r =
      imd::with_kernel(Kernel{true, false, true}, [&]<bool F, bool B, bool G>(KernelFlags<F, B, G>) {
        ++calls;
        return F && !B && G ? 2.5 : -1.0;
      });
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(r, 2.5);
}

TEST(KernelFor, FrictionComesFromTheContactLawsInUse) {
  using imd::test::make_system;
  EXPECT_FALSE(imd::kernel_for(make_system({10, 10, 10}, 0.0)).friction);
  EXPECT_TRUE(imd::kernel_for(make_system({10, 10, 10}, 0.1)).friction);
  imd::System grains_slip = make_system({10, 10, 10}, 0.0, 3.0);
  EXPECT_FALSE(imd::kernel_for(grains_slip).friction);
  grains_slip.intruder_law.mu = 0.2;  // only the intruder's pairs have friction
  EXPECT_TRUE(imd::kernel_for(grains_slip).friction);
  imd::System no_intruder = make_system({10, 10, 10}, 0.0);
  no_intruder.intruder_law.mu = 0.2;  // a law no pair uses
  EXPECT_FALSE(imd::kernel_for(no_intruder).friction);
  // The guard and the books as asked, the books always on without friction.
  const imd::System frictional = make_system({10, 10, 10}, 0.1);
  EXPECT_EQ(imd::kernel_for(frictional, true, false), (Kernel{true, false, true}));
  EXPECT_EQ(imd::kernel_for(make_system({10, 10, 10}, 0.0), false, false), (Kernel{false, true, false}));
}

// The time loop's kernel is the scene's features: friction, books, guard; the kernel that runs
// without friction is the booked one either way (the books flag still decides the guard's ledger).
TEST(StepLoop, RunsTheKernelOfItsFeatures) {
  imd::StepParams p;
  p.threads = 1;
  p.xi = 0.0;
  for (const double mu : {0.0, 0.1})
    for (const bool books : {false, true})
      for (const imd::Guard guard : {imd::Guard::None, imd::Guard::Adapt}) {
        p.books = books;
        p.guard = guard;
        const imd::Simulation sim(imd::test::random_fluid(0.2, {8, 8, 8}, mu, 4u, 2.0), p);
        const bool guarded = guard != imd::Guard::None;
        EXPECT_EQ(sim.features().kernel(), (Kernel{mu > 0.0, books, guarded}));
        EXPECT_EQ(sim.features().kernel().normalised(), (Kernel{mu > 0.0, books || mu == 0.0, guarded}));
      }
}

// Without noise the loop never enters the noise kick (no random numbers drawn); without an
// intruder no work of the external force is booked, whatever the force.
TEST(StepLoop, SkipsTheNoiseAndTheIntruderWhereTheSceneHasNone) {
#ifndef INTRUDERMD_TIMERS
  GTEST_SKIP() << "the phase timers are compiled out: the noise phase cannot be seen";
#endif
  imd::StepParams p;
  p.threads = 1;
  p.n_kick = 10;
  for (const double xi : {0.0, 1.0})
    for (const double k : {0.0, 2.0}) {
      SCOPED_TRACE(::testing::Message() << "xi " << xi << ", k " << k);
      p.xi = xi;
      imd::System sys = imd::test::random_fluid(0.2, {8, 8, 8}, 0.1, 7u, k);
      sys.external_force = 5.0;
      imd::Simulation sim(std::move(sys), p);
      sim.advance(40);
      const double noise_seconds = sim.timers().seconds[static_cast<int>(imd::Phase::Noise)];
      if (xi > 0.0) {
        EXPECT_GT(noise_seconds, 0.0);
        EXPECT_NE(sim.books().noise_input, 0.0);
      } else {
        EXPECT_EQ(noise_seconds, 0.0);
        EXPECT_EQ(sim.books().noise_input, 0.0);
      }
      if (k > 0.0)
        EXPECT_GT(sim.books().external_work, 0.0) << "the intruder is pulled along +x";
      else
        EXPECT_EQ(sim.books().external_work, 0.0);
    }
}

}  // namespace

#pragma once
// The features that change the work inside the per-pair and per-particle loops (the force loops,
// the intruder's pairs, the kicks), always in this order and with these names:
//   Friction  tangential forces, torques and spins;
//   Books     friction's exact work booked: the frictional force per particle in the force loop
//             and friction's power in the kicks (without friction there is nothing to book, and
//             only the booked kernels exist);
//   Guarded   the step guard's rates (closing rate and stiffness of each contact).
// The time loop holds them as a runtime Kernel and each kernel's entry turns them into template
// arguments with with_kernel, once a call: its loops carry no code for a feature the scene lacks,
// and the instantiations are the ones with_kernel generates, none listed by hand. Everything else
// (the intruder, the noise) is a runtime `if` outside the loops.
#include <utility>

namespace imd {

struct Kernel {
  bool friction = false;
  bool books = true;
  bool guarded = false;
  // What with_kernel runs: without friction the books flag is moot and taken as on.
  Kernel normalised() const { return {friction, books || !friction, guarded}; }
  bool operator==(const Kernel&) const = default;
};

// The compile-time form of a Kernel, handed to with_kernel's callable.
template <bool Friction, bool Books, bool Guarded>
struct KernelFlags {
  static constexpr bool friction = Friction;
  static constexpr bool books = Books;
  static constexpr bool guarded = Guarded;
  static constexpr Kernel runtime() { return {Friction, Books, Guarded}; }
};

namespace detail {

template <bool Friction, bool Books, class F>
decltype(auto) with_guard(bool guarded, F&& f) {
  if (guarded) return std::forward<F>(f)(KernelFlags<Friction, Books, true>{});
  return std::forward<F>(f)(KernelFlags<Friction, Books, false>{});
}

}  // namespace detail

// Calls f(KernelFlags<Friction, Books, Guarded>{}) for the normalised kernel k: one of six.
// f is typically a template lambda, [&]<bool F, bool B, bool G>(KernelFlags<F, B, G>) {...}, and
// returns the same type for every kernel.
template <class F>
decltype(auto) with_kernel(Kernel k, F&& f) {
  if (!k.friction) return detail::with_guard<false, true>(k.guarded, std::forward<F>(f));
  if (k.books) return detail::with_guard<true, true>(k.guarded, std::forward<F>(f));
  return detail::with_guard<true, false>(k.guarded, std::forward<F>(f));
}

}  // namespace imd

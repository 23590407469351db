#pragma once
// Internal to src/analysis: the Eigen headers the fits use (dense matrices, their QR, and the
// symmetric eigensolver of the confidence regions).
// GCC 12 with AVX-512 reports the deliberately undefined operand of an intrinsic that Eigen's
// reductions use (_mm512_extractf64x4_pd) as maybe uninitialized: GCC bug 105593. Off for Eigen alone.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

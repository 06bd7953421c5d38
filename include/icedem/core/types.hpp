#pragma once
// Basic types shared by every icedem header.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

/// Forces inlining of the small per-pair and per-particle kernels: at -O2 GCC otherwise keeps
/// Eigen's cross products and the bond rotations out of line in the OpenMP-outlined loops
/// (measured: 2x slower bond stage). Sanitizer builds (and ICEDEM_NO_FORCED_INLINE) leave the
/// choice to the compiler: they check correctness, not speed, and flattening the kernels into
/// instrumented code is most of their compile time.
#if defined(__SANITIZE_ADDRESS__) && !defined(ICEDEM_NO_FORCED_INLINE)
#define ICEDEM_NO_FORCED_INLINE 1
#endif
#if defined(__GNUC__) && !defined(ICEDEM_NO_FORCED_INLINE)
#define ICEDEM_INLINE [[gnu::always_inline, gnu::flatten]] inline
#else
#define ICEDEM_INLINE inline
#endif
/// The same for the loop bodies handed to parallel_for and friends (core/parallel.hpp): a lambda
/// called from the parallel and the serial branch is otherwise left out of line by GCC in the
/// OpenMP-outlined loop (measured: +12 % on the integrator). Goes after the parameter list.
#if defined(__GNUC__) && !defined(ICEDEM_NO_FORCED_INLINE)
#define ICEDEM_LAMBDA_INLINE __attribute__((always_inline))
#else
#define ICEDEM_LAMBDA_INLINE
#endif

namespace icedem {

/// Index of a particle, bond or pair inside a store (not stable across reordering).
using index_t = std::int32_t;
/// Stable global particle id (survives reordering and restarts).
using id_t = std::int64_t;

template <class S>
using Vec3 = Eigen::Matrix<S, 3, 1>;
template <class S>
using Mat3 = Eigen::Matrix<S, 3, 3>;
template <class S>
using Mat3X = Eigen::Matrix<S, 3, Eigen::Dynamic>;
template <class S>
using ArrayX = Eigen::Array<S, Eigen::Dynamic, 1>;

/// Standard gravity [m/s^2] (ISO 80000-3).
inline constexpr double standard_gravity = 9.80665;
inline constexpr double pi = 3.14159265358979323846;

/// Cross and dot products of small vectors written out: at -O2 GCC leaves Eigen's cross() and
/// dot() out of line inside the large OpenMP-outlined kernels (a call, spills and reloads for
/// six multiplications); these always inline.
template <class A, class B>
[[gnu::always_inline]] inline auto cross3(const A& a, const B& b) {
  using S = typename A::Scalar;
  return Vec3<S>(a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]);
}
template <class A, class B>
[[gnu::always_inline]] inline auto dot3(const A& a, const B& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

template <class S>
concept Scalar = std::is_same_v<S, float> || std::is_same_v<S, double>;

/// Stiffnesses of one link between two bodies (N/m for forces, N m/rad for moments): axial,
/// shear, twist and bending. A bond model reports them per bond; the time-step guard reads them.
struct LinkStiffness {
  double kn = 0, ks = 0, kt = 0, kb = 0;
};

}  // namespace icedem

#pragma once
// Breakage criteria for parallel bonds: which stress exceeds which strength, and why.
#include <cmath>
#include <concepts>
#include <cstdint>

#include "../core/error.hpp"
#include "../core/types.hpp"

namespace icedem {

/// Stresses at the bond periphery (beam theory), split by the term that produced them.
template <class S>
struct BondStress {
  S sigma_normal = 0;   ///< F_n / A (tension > 0), or |F_n| / A in the literal form [Pa]
  S sigma_bending = 0;  ///< beta |M_b| R / I [Pa]
  S tau_shear = 0;      ///< |F_s| / A [Pa]
  S tau_twist = 0;      ///< beta |M_t| R / J [Pa]
  S compression = 0;    ///< sigma_n = -F_n / A, compression > 0, for the Mohr-Coulomb term [Pa]
  [[nodiscard]] S sigma() const { return sigma_normal + sigma_bending; }
  [[nodiscard]] S tau() const { return tau_shear + tau_twist; }
};

enum class BreakMode : std::uint8_t { none = 0, tensile = 1, shear = 2 };
/// The term that contributed most to the failing stress.
enum class BreakTerm : std::uint8_t {
  none = 0,
  normal_force = 1,
  bending = 2,
  shear_force = 3,
  twist = 4
};

inline const char* to_string(BreakMode m) {
  switch (m) {
    case BreakMode::tensile:
      return "tensile";
    case BreakMode::shear:
      return "shear";
    default:
      return "none";
  }
}
inline const char* to_string(BreakTerm t) {
  switch (t) {
    case BreakTerm::normal_force:
      return "normal_force";
    case BreakTerm::bending:
      return "bending";
    case BreakTerm::shear_force:
      return "shear_force";
    case BreakTerm::twist:
      return "twist";
    default:
      return "none";
  }
}

/// Outcome of a breakage check.
template <class S>
struct BreakCheck {
  BreakMode mode = BreakMode::none;
  BreakTerm term = BreakTerm::none;
  S ratio = 0;  ///< stress / strength of the failing mode (largest ratio if none failed)
  [[nodiscard]] bool broken() const { return mode != BreakMode::none; }
};

namespace detail {
/// Shared decision: tensile when sigma > sn, shear when tau > tb; if both, the larger ratio.
template <class S>
inline BreakCheck<S> decide(const BondStress<S>& st, S sn, S tb) {
  BreakCheck<S> c;
  const S s = st.sigma(), t = st.tau();
  const S rt = sn > S(0) ? s / sn : (s > S(0) ? S(INFINITY) : S(0));
  const S rs = tb > S(0) ? t / tb : (t > S(0) ? S(INFINITY) : S(0));
  const bool ft = s > sn, fs = t > tb;
  if (ft && (!fs || rt >= rs)) {
    c.mode = BreakMode::tensile;
    c.term = st.sigma_normal >= st.sigma_bending ? BreakTerm::normal_force : BreakTerm::bending;
    c.ratio = rt;
  } else if (fs) {
    c.mode = BreakMode::shear;
    c.term = st.tau_shear >= st.tau_twist ? BreakTerm::shear_force : BreakTerm::twist;
    c.ratio = rs;
  } else {
    c.ratio = rt > rs ? rt : rs;
  }
  return c;
}
}  // namespace detail

/// The seed paper's criterion (Ji et al. 2016): tensile sigma > sigma_b^n, shear tau > tau_b with
/// tau_b = sigma_b^s + mu_b sigma_n (sigma_n compression > 0), floored at 0.
template <class S = double>
struct MohrCoulomb {
  struct params {
    S tensile_strength = 0.6e6;  ///< sigma_b^n [Pa]
    S shear_strength = 0.6e6;    ///< sigma_b^s, cohesion [Pa]
    S friction = 0.0;            ///< mu_b [-]
  };
  params p;
  MohrCoulomb() = default;
  explicit MohrCoulomb(const params& q) : p(q) {
    require_positive("bond tensile strength", static_cast<double>(p.tensile_strength));
    require_positive("bond shear strength", static_cast<double>(p.shear_strength));
    require_non_negative("bond friction", static_cast<double>(p.friction));
  }
  /// Shear strength at a given normal stress (compression > 0) and strength scales.
  [[nodiscard]] S shear_strength_at(S compression, S scale_s = 1) const {
    const S t = p.shear_strength * scale_s + p.friction * compression;
    return t > S(0) ? t : S(0);
  }
  [[nodiscard]] BreakCheck<S> check(const BondStress<S>& st, S scale_n = 1, S scale_s = 1) const {
    return detail::decide(st, p.tensile_strength * scale_n,
                          shear_strength_at(st.compression, scale_s));
  }
  static constexpr bool can_break = true;
};

/// Plain Potyondy-Cundall: tensile sigma > sigma_b^n, shear tau > sigma_b^s (no friction term).
template <class S = double>
struct TensionShear {
  struct params {
    S tensile_strength = 0.6e6;
    S shear_strength = 0.6e6;
  };
  params p;
  TensionShear() = default;
  explicit TensionShear(const params& q) : p(q) {
    require_positive("bond tensile strength", static_cast<double>(p.tensile_strength));
    require_positive("bond shear strength", static_cast<double>(p.shear_strength));
  }
  [[nodiscard]] BreakCheck<S> check(const BondStress<S>& st, S scale_n = 1, S scale_s = 1) const {
    return detail::decide(st, p.tensile_strength * scale_n, p.shear_strength * scale_s);
  }
  static constexpr bool can_break = true;
};

/// Bonds never break (elastic tests). The null breakage policy.
template <class S = double>
struct NeverBreak {
  struct params {};
  [[nodiscard]] BreakCheck<S> check(const BondStress<S>&, S = 1, S = 1) const { return {}; }
  static constexpr bool can_break = false;
};

template <class B, class S>
concept BreakagePolicy = requires(const B& b, const BondStress<S>& st, S s) {
  { b.check(st, s, s) } -> std::same_as<BreakCheck<S>>;
  { B::can_break } -> std::convertible_to<bool>;
};

static_assert(BreakagePolicy<MohrCoulomb<double>, double>);
static_assert(BreakagePolicy<TensionShear<double>, double>);
static_assert(BreakagePolicy<NeverBreak<double>, double>);

}  // namespace icedem

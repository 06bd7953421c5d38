#pragma once
// Standard (algebraic) ice actions on upward-breaking conical structures, to set beside the DEM
// cone loads: ISO 19906 Annex A.8.2.4.4 (Croasdale's elastic-beam method) and Ralston's
// plastic-limit method in the form suggested by IEC 61400-3. The formulas follow the open-source
// IceFloe module of OpenFAST (modules/icefloe/src/icefloe/IceFlexISO.f90 for Croasdale,
// IceFlexIEC.f90 for Ralston) as written out, symbol by symbol, in
// shared/reference/iso19906.md, which also holds the worked example the unit tests reproduce.
//
// Everything here is a pure function of its input: SI units throughout, except that the angles
// in ConeIceInput (alpha, theta, phi) are given in DEGREES; the functions convert them.
#include <cmath>
#include <numbers>
#include <string>

#include "../core/error.hpp"

namespace icedem::iso {

namespace detail {
inline constexpr double kDeg = std::numbers::pi / 180.0;
inline std::string fmt(double v) { return icedem::detail::fmt_value(v); }
}  // namespace detail

/// Ice, structure and rubble parameters shared by both methods (iso19906.md "Symbols").
/// SI units; ANGLES IN DEGREES. The defaults are the worked example of iso19906.md (IceFloe's ISO
/// test input); the example gives no cone-top diameter, so D_T defaults to 0 (a cone without a
/// neck: Ralston's ride-up weight then covers the whole cone face; Croasdale does not use D_T).
struct ConeIceInput {
  double h = 1.0;          ///< level-ice thickness [m]
  double D = 5.0;          ///< waterline diameter of the cone [m]
  double D_T = 0.0;        ///< cone-top (neck) diameter [m], 0 <= D_T <= D (Ralston only)
  double alpha = 60.0;     ///< cone angle from the horizontal [deg], in (0, 90)
  double mu = 0.15;        ///< ice-structure friction coefficient [-]
  double mu_i = 0.05;      ///< ice-ice friction coefficient [-] (Croasdale rubble terms)
  double sigma_f = 0.7e6;  ///< flexural strength [Pa]
  double E = 8.0e9;        ///< ice (elastic) modulus [Pa] (Croasdale)
  double nu = 0.3;         ///< Poisson ratio [-], in [0, 0.5) (Croasdale)
  double rho_i = 916.2;    ///< ice density [kg/m^3], below rho_w (ice floats)
  double rho_w = 999.8;    ///< water density [kg/m^3]
  double h_r = 3.0;        ///< rubble height (Croasdale) / ride-up thickness (Ralston) [m], >= 0
  double e = 0.3;          ///< rubble porosity [-], in [0, 1)
  double theta = 40.0;     ///< rubble slope angle [deg], in (0, alpha]
  double phi = 45.0;       ///< rubble internal friction angle [deg], in [0, 90)
  double c = 0.0;          ///< rubble cohesion [Pa], >= 0
  double g = 9.80665;      ///< gravitational acceleration [m/s^2]

  /// Throws icedem::InputError naming the field and its value for a non-finite or non-physical
  /// value, or an inconsistent pair (D_T > D, theta > alpha, rho_i >= rho_w). Conditions that
  /// only one method needs (friction low enough for the cone angle) are checked by croasdale()
  /// and ralston() themselves.
  void validate() const {
    require_positive("h (ice thickness)", h);
    require_positive("D (waterline diameter)", D);
    require_non_negative("D_T (cone-top diameter)", D_T);
    require(D_T <= D, "D_T (cone-top diameter)", D_T,
            "<= D (waterline diameter) = " + detail::fmt(D));
    require(std::isfinite(alpha) && alpha > 0.0 && alpha < 90.0, "alpha (cone angle, deg)", alpha,
            "in (0, 90) degrees");
    require_non_negative("mu (ice-structure friction)", mu);
    require_non_negative("mu_i (ice-ice friction)", mu_i);
    require_positive("sigma_f (flexural strength)", sigma_f);
    require_positive("E (ice modulus)", E);
    require(std::isfinite(nu) && nu >= 0.0 && nu < 0.5, "nu (Poisson ratio)", nu, "in [0, 0.5)");
    require_positive("rho_w (water density)", rho_w);
    require_positive("rho_i (ice density)", rho_i);
    require(rho_i < rho_w, "rho_i (ice density)", rho_i,
            "below rho_w (water density) = " + detail::fmt(rho_w) + " (floating ice)");
    require_non_negative("h_r (rubble height / ride-up thickness)", h_r);
    require(std::isfinite(e) && e >= 0.0 && e < 1.0, "e (rubble porosity)", e, "in [0, 1)");
    require(std::isfinite(theta) && theta > 0.0 && theta <= alpha,
            "theta (rubble slope angle, deg)", theta,
            "in (0, alpha] with alpha = " + detail::fmt(alpha) + " degrees");
    require(std::isfinite(phi) && phi >= 0.0 && phi < 90.0, "phi (rubble friction angle, deg)", phi,
            "in [0, 90) degrees");
    require_non_negative("c (rubble cohesion)", c);
    require_positive("g (gravity)", g);
  }
};

// ------------------------------------------------------------------------------------------------
// Croasdale (ISO 19906 A.8.2.4.4; IceFloe IceFlexISO.f90)
// ------------------------------------------------------------------------------------------------

/// Which Croasdale terms enter the load (IceFloe's includeHb/Hp/Hr/Hl/Ht, includeLc).
struct CroasdaleOptions {
  bool three_d = true;   ///< 3D form l_c = D + pi^2 L_c / 4; false: 2D form l_c = D
  bool breaking = true;  ///< H_B, also the only term in the denominator 1 - H_B/(sigma_f l_c h)
  bool pushing = true;   ///< H_P, pushing the sheet through the rubble
  bool ride_up = true;   ///< H_R, pushing the ride-up ice up the slope through the rubble
  bool lifting = true;   ///< H_L, lifting the rubble ahead of the breaking sheet
  bool turning = true;   ///< H_T, turning the ice blocks at the cone top
};

/// Every term of Croasdale's method [N unless noted]. A switched-off term is 0.
struct CroasdaleTerms {
  double L_c = 0;  ///< characteristic length [E h^3 / (12 rho_w g (1 - nu^2))]^(1/4) [m]
  double l_c = 0;  ///< circumferential crack length D + pi^2 L_c / 4 (2D form: D) [m]
  double xi = 0;   ///< (sin a + mu cos a) / (cos a - mu sin a) [-]
  double H_B = 0;  ///< breaking 0.68 xi sigma_f (rho_w g h^5 / E)^(1/4) l_c
  double H_P = 0;  ///< pushing the sheet through the rubble
  double H_R = 0;  ///< ride-up through the rubble, D P / (cos a - mu sin a)
  double H_L = 0;  ///< lifting the rubble
  double H_T = 0;  ///< turning the blocks at the top
  double H = 0;    ///< total horizontal (H_B + H_P + H_R + H_L + H_T) / (1 - H_B / (sigma_f l_c h))
  double V_B = 0;  ///< vertical breaking load H_B / xi (2D wedge; iso19906.md)
};

/// Croasdale's horizontal ice action on an upward-breaking cone, term by term (iso19906.md
/// "Croasdale (ISO 19906)"; IceFloe IceFlexISO.f90 functions l_c, xi, H_b, H_p, H_r, H_l, H_t and
/// initFlexISO for the sum). Throws InputError for invalid input, for a friction that makes
/// cos a - mu sin a <= 0 (xi unbounded) or, with turning on, sin a - mu cos a <= 0, and for a
/// breaking denominator 1 - H_B/(sigma_f l_c h) <= 0.
[[nodiscard]] inline CroasdaleTerms croasdale(const ConeIceInput& in, CroasdaleOptions opt = {}) {
  in.validate();
  const double a = in.alpha * detail::kDeg, th = in.theta * detail::kDeg,
               ph = in.phi * detail::kDeg;
  const double sa = std::sin(a), ca = std::cos(a), ta = std::tan(a);
  const double cot_a = ca / sa, cot_t = 1.0 / std::tan(th);
  const double g = in.g, h = in.h, D = in.D, hr = in.h_r, mu = in.mu, mui = in.mu_i;
  const double den_xi = ca - in.mu * sa;
  require(den_xi > 0.0, "mu (ice-structure friction)", mu,
          "below cot(alpha) = " + detail::fmt(cot_a) +
              " (else cos a - mu sin a <= 0: the ice cannot slide up the cone)");

  CroasdaleTerms t;
  t.L_c = std::pow(in.E * h * h * h / (12.0 * in.rho_w * g * (1.0 - in.nu * in.nu)), 0.25);
  t.l_c = opt.three_d ? D + std::numbers::pi * std::numbers::pi * t.L_c / 4.0 : D;
  t.xi = (sa + mu * ca) / den_xi;

  const double ratio = 1.0 - std::tan(th) / ta;      // IceFloe angleRatio(theta, alpha)
  const double w_rub = in.rho_i * g * (1.0 - in.e);  // buoyant-free unit weight of the rubble
  if (opt.breaking)
    t.H_B = 0.68 * t.xi * in.sigma_f * std::pow(in.rho_w * g * std::pow(h, 5) / in.E, 0.25) * t.l_c;
  if (opt.pushing) t.H_P = D * hr * hr * mui * w_rub * ratio * ratio / (2.0 * std::tan(th));
  if (opt.ride_up) {
    const double P = 0.5 * mui * (mui + mu) * w_rub * hr * hr * sa * (cot_t - cot_a) * ratio +
                     0.5 * (mui + mu) * w_rub * hr * hr * ca * cot_a * ratio +
                     hr * h * in.rho_i * g * (sa + mu * ca) / sa;
    t.H_R = D * P / den_xi;
  }
  if (opt.lifting)
    t.H_L = (0.5 * hr * w_rub * ((cot_t - cot_a) + std::tan(ph) * ratio) + in.c) * t.xi * D * hr *
            ratio;
  if (opt.turning) {
    const double den_t = sa - mu * ca;
    require(
        den_t > 0.0, "mu (ice-structure friction)", mu,
        "below tan(alpha) = " + detail::fmt(ta) + " for the turning term (sin a - mu cos a > 0)");
    t.H_T = 1.5 * D * h * h * in.rho_i * g * ca / den_t;
  }
  const double sum = t.H_B + t.H_P + t.H_R + t.H_L + t.H_T;
  double den = 1.0;
  if (opt.breaking) {
    const double r = t.H_B / (in.sigma_f * t.l_c * h);  // = 0.68 xi (rho_w g h / E)^(1/4)
    require(r < 1.0, "H_B/(sigma_f l_c h) (breaking ratio)", r,
            "below 1 (lower mu or alpha, or a stiffer ice E)");
    den = 1.0 - r;
  }
  t.H = sum / den;
  t.V_B = t.H_B / t.xi;
  return t;
}

// ------------------------------------------------------------------------------------------------
// Ralston (plastic limit; IEC 61400-3 form; IceFloe IceFlexIEC.f90)
// ------------------------------------------------------------------------------------------------

/// Ralston options.
struct RalstonOptions {
  /// Density in G = rho g D^2 / (4 sigma_f h): rho_w per ISO 19906 (true), rho_i as IceFloe's
  /// IceFlexIEC.f90 codes it (false).
  bool use_water_density_in_G = true;
  double Y = 2.711;      ///< plastic yield constant (Tresca yield criterion)
  bool breaking = true;  ///< include H_B
  bool ride_up = true;   ///< include H_R
};

/// Every term of Ralston's method. A switched-off load term is 0 (G, x, g_R, f, W and the
/// A coefficients are always filled).
struct RalstonTerms {
  double G = 0;    ///< rho g D^2 / (4 sigma_f h) [-]
  double x = 0;    ///< 1 + (3 G + Y/2)^(-1/2) [-]
  double g_R = 0;  ///< (sin a + a / cos a) / ((pi/2) sin^2 a + 2 mu a cos a), a in rad [-]
  double H_B = 0;  ///< breaking (sigma_f h^2/3) A4 [G (x-1)(x+2) + (1 + Y x ln x)/(x-1)] [N]
  double W = 0;    ///< ride-up weight rho_i g h_r (D^2 - D_T^2) / (4 cos a) [N]
  double f = 0;    ///< sin a + mu K(k) cos a, k = sin a [-]
  double H_R = 0;  ///< ride-up W [tan a + mu (E(k) - f g_R cos a)] / (1 - mu g_R) [N]
  double H = 0;    ///< total horizontal H_B + H_R [N]
  /// A-coefficient form H = [A1 sigma_f h^2 + A2 rho g h D^2 + A3 rho_i g h_r (D^2 - D_T^2)] A4,
  /// rho the density used in G (rho_w per ISO). Each is filled regardless of the switches.
  double A1 = 0;  ///< (1 + Y x ln x) / (3 (x - 1)) [-]
  double A2 = 0;  ///< (x - 1)(x + 2) / 12 [-]
  double A3 = 0;  ///< [tan a + mu (E(k) - f g_R cos a)] / (4 sin a) [-]
  double A4 = 0;  ///< tan a / (1 - mu g_R) [-]
};

/// Ralston's horizontal ice action on an upward-breaking cone (iso19906.md "Ralston"; IceFloe
/// IceFlexIEC.f90 functions g_r, H_b, H_r; complete elliptic integrals by std::comp_ellint_1/2
/// with modulus k = sin(alpha), where IceFloe uses the Abramowitz & Stegun polynomial fits
/// 17.3.34/17.3.36). Throws InputError for invalid input and for 1 - mu g_R <= 0.
[[nodiscard]] inline RalstonTerms ralston(const ConeIceInput& in, RalstonOptions opt = {}) {
  in.validate();
  require(std::isfinite(opt.Y) && opt.Y > 0.0, "Y (Ralston yield constant)", opt.Y,
          "finite and > 0");
  const double a = in.alpha * detail::kDeg;
  const double sa = std::sin(a), ca = std::cos(a), ta = std::tan(a);
  const double h = in.h, D = in.D, mu = in.mu, Y = opt.Y;
  const double rho_G = opt.use_water_density_in_G ? in.rho_w : in.rho_i;

  RalstonTerms t;
  t.G = rho_G * in.g * D * D / (4.0 * in.sigma_f * h);
  t.x = 1.0 + 1.0 / std::sqrt(3.0 * t.G + 0.5 * Y);
  t.g_R = (sa + a / ca) / (0.5 * std::numbers::pi * sa * sa + 2.0 * mu * a * ca);
  const double den = 1.0 - mu * t.g_R;
  require(den > 0.0, "mu (ice-structure friction)", mu,
          "such that 1 - mu g_R > 0 (g_R = " + detail::fmt(t.g_R) +
              " at alpha = " + detail::fmt(in.alpha) + " deg)");
  const double k = sa;
  const double Kk = std::comp_ellint_1(k), Ek = std::comp_ellint_2(k);
  t.f = sa + mu * Kk * ca;
  t.W = in.rho_i * in.g * in.h_r * (D * D - in.D_T * in.D_T) / (4.0 * ca);

  t.A4 = ta / den;
  t.A1 = (1.0 + Y * t.x * std::log(t.x)) / (3.0 * (t.x - 1.0));
  t.A2 = (t.x - 1.0) * (t.x + 2.0) / 12.0;
  t.A3 = (ta + mu * (Ek - t.f * t.g_R * ca)) / (4.0 * sa);

  if (opt.breaking)
    t.H_B = in.sigma_f * h * h / 3.0 * t.A4 *
            (t.G * (t.x - 1.0) * (t.x + 2.0) + (1.0 + Y * t.x * std::log(t.x)) / (t.x - 1.0));
  if (opt.ride_up) t.H_R = t.W * (ta + mu * (Ek - t.f * t.g_R * ca)) / den;
  t.H = t.H_B + t.H_R;
  return t;
}

// ------------------------------------------------------------------------------------------------
// Breaking frequency (IEC 61400-3 Annex E)
// ------------------------------------------------------------------------------------------------

/// Band of ice-breaking frequencies on a narrow cone [Hz].
struct FrequencyBand {
  double f_min = 0;  ///< v / (7 h)
  double f_max = 0;  ///< v / (4 h)
};

/// f_b = v / (K h) with K = 4..7 (IEC 61400-3 Annex E; IceFloe IceFlexIEC.f90 freqParamK):
/// returns {v/(7h), v/(4h)}. v drift speed [m/s] >= 0, h ice thickness [m] > 0.
[[nodiscard]] inline FrequencyBand breaking_frequency_band(double v, double h) {
  require_non_negative("v (ice drift speed)", v);
  require_positive("h (ice thickness)", h);
  return {v / (7.0 * h), v / (4.0 * h)};
}

}  // namespace icedem::iso

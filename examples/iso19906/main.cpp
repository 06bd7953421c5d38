// iso19906: the standard's estimate of the ice action on an upward-breaking cone, both methods of
// ISO 19906 A.8.2.4.4 (Croasdale's elastic beam, Ralston's plastic limit / IEC 61400-3), every
// term, for the inputs given; the defaults are the worked example of
// shared/reference/iso19906.md (IceFloe's ISO test input; no cone-top diameter is given there, so
// --neck-diameter defaults to 0). These are the numbers to set beside the DEM cone loads.
//
// stdout: a table of every term, then (last line) one JSON object, also written to
// <out>/summary.json. Bad input: exit status 2 and one line on stderr.
#include <cstdio>
#include <icedem/iso19906.hpp>
#include <iostream>
#include <string>
#include <vector>

#include "common/cli.hpp"

namespace {

using icedem::cli::Json;
using icedem::cli::Options;
using icedem::cli::UsageError;

void row(const char* name, double v, const char* unit, const char* what) {
  std::printf("  %-6s %14.6g %-5s %s\n", name, v, unit, what);
}

int run(int argc, char** argv) {
  Options o("iso19906",
            "ISO 19906 ice action on a conical structure (Croasdale and Ralston), every term");
  using icedem::cli::positive_up_to;
  using icedem::cli::within;
  o.add("ice-thickness", "1", "level-ice thickness h [m]", within(1e-3, 100));
  o.add("waterline-diameter", "5", "cone waterline diameter D [m]", within(1e-2, 1e3));
  o.add("neck-diameter", "0", "cone-top (neck) diameter D_T [m], <= D (Ralston ride-up weight)",
        within(0, 1e3));
  o.add("cone-angle", "60", "cone angle from the horizontal alpha [deg]", {0, 90, true, true});
  o.add("structure-friction", "0.15", "ice-structure friction mu [-]", within(0, 10));
  o.add("ice-friction", "0.05", "ice-ice friction mu_i [-] (Croasdale rubble terms)",
        within(0, 10));
  o.add("flexural-strength", "0.7e6", "ice flexural strength sigma_f [Pa]", within(1e3, 1e9));
  o.add("ice-modulus", "8e9", "ice modulus E [Pa] (Croasdale)", within(1e6, 1e13));
  o.add("poisson-ratio", "0.3", "ice Poisson ratio nu [-]", {0, 0.5, false, true});
  o.add("ice-density", "916.2", "ice density rho_i [kg/m^3]", within(10, 1e5));
  o.add("water-density", "999.8", "water density rho_w [kg/m^3]", within(10, 1e5));
  o.add("rubble-height", "3", "rubble height (Croasdale) / ride-up thickness (Ralston) h_r [m]",
        within(0, 1e3));
  o.add("porosity", "0.3", "rubble porosity e [-]", {0, 1, false, true});
  o.add("rubble-angle", "40", "rubble slope angle theta [deg], <= cone-angle", {0, 90, true, true});
  o.add("rubble-friction-angle", "45", "rubble friction angle phi [deg]", {0, 90, false, true});
  o.add("cohesion", "0", "rubble cohesion c [Pa]", within(0, 1e9));
  o.add("gravity", "9.80665", "gravitational acceleration g [m/s^2]", positive_up_to(100));
  o.add("drift-speed", "0", "ice drift speed v [m/s]; > 0 adds the breaking frequency band",
        within(0, 20));
  o.flag("two-d", "Croasdale 2D form: crack length l_c = D instead of D + pi^2 L_c / 4");
  o.flag("ralston-ice-density-in-g", "Ralston G with rho_i as IceFloe codes it (ISO: rho_w)");
  o.add("out", "out/iso19906", "output directory (summary.json)");
  o.flag("quiet", "print only the JSON line");
  if (!o.parse(argc, argv)) return 0;

  icedem::iso::ConeIceInput in;
  in.h = o.positive("ice-thickness");
  in.D = o.positive("waterline-diameter");
  in.D_T = o.non_negative("neck-diameter");
  in.alpha = o.in_range("cone-angle", 0, 90, true, true);
  in.mu = o.non_negative("structure-friction");
  in.mu_i = o.non_negative("ice-friction");
  in.sigma_f = o.positive("flexural-strength");
  in.E = o.positive("ice-modulus");
  in.nu = o.in_range("poisson-ratio", 0, 0.5, false, true);
  in.rho_i = o.positive("ice-density");
  in.rho_w = o.positive("water-density");
  in.h_r = o.non_negative("rubble-height");
  in.e = o.in_range("porosity", 0, 1, false, true);
  in.theta = o.num("rubble-angle");
  if (in.theta > in.alpha)
    throw UsageError("--rubble-angle = " + o.str("rubble-angle") +
                     ": must be <= --cone-angle = " + o.str("cone-angle"));
  in.phi = o.in_range("rubble-friction-angle", 0, 90, false, true);
  in.c = o.non_negative("cohesion");
  in.g = o.positive("gravity");
  const double v = o.non_negative("drift-speed");
  if (in.D_T > in.D)
    throw UsageError("--neck-diameter = " + o.str("neck-diameter") +
                     ": must be <= --waterline-diameter = " + o.str("waterline-diameter"));
  if (!(in.rho_i < in.rho_w))
    throw UsageError("--ice-density = " + o.str("ice-density") +
                     ": must be below --water-density = " + o.str("water-density"));
  const bool two_d = o.flag_value("two-d");
  const bool rho_i_in_G = o.flag_value("ralston-ice-density-in-g");
  const bool quiet = o.flag_value("quiet");
  const std::string out_dir = icedem::cli::prepare_out(o).string();

  icedem::iso::CroasdaleOptions co;
  co.three_d = !two_d;
  icedem::iso::RalstonOptions ro;
  ro.use_water_density_in_G = !rho_i_in_G;
  icedem::iso::CroasdaleTerms cr;
  icedem::iso::RalstonTerms ra;
  try {
    cr = icedem::iso::croasdale(in, co);
    ra = icedem::iso::ralston(in, ro);
  } catch (const icedem::InputError& e) {  // what the standard cannot take, by the options
    throw icedem::cli::iso_refusal(o, e.what(),
                                   {{"mu_i", {"ice-friction"}},
                                    {"mu (", {"structure-friction", "cone-angle"}},
                                    {"H_B/", {"structure-friction", "cone-angle", "ice-modulus"}},
                                    {"sigma_f", {"flexural-strength"}},
                                    {"E (", {"ice-modulus"}},
                                    {"theta", {"rubble-angle", "cone-angle"}},
                                    {"h_r", {"rubble-height"}}},
                                   "the inputs");
  }
  const double sh2 = in.sigma_f * in.h * in.h;
  const double Dh = in.D / in.h;
  const char* regime = Dh < 30   ? "narrow (D/h < 30: broken ice clears, periodic breaking)"
                       : Dh > 50 ? "wide (D/h > 50: rubble piles up)"
                                 : "transition (30 <= D/h <= 50)";

  if (!quiet) {
    std::printf("ISO 19906 ice action on a %.4g deg cone, D = %.4g m, D_T = %.4g m, h = %.4g m\n",
                in.alpha, in.D, in.D_T, in.h);
    std::printf("  sigma_f = %.4g Pa, E = %.4g Pa, nu = %.4g, rho_i = %.6g, rho_w = %.6g kg/m^3\n",
                in.sigma_f, in.E, in.nu, in.rho_i, in.rho_w);
    std::printf(
        "  mu = %.4g, mu_i = %.4g, h_r = %.4g m, e = %.4g, theta = %.4g deg, "
        "phi = %.4g deg, c = %.4g Pa, g = %.6g\n",
        in.mu, in.mu_i, in.h_r, in.e, in.theta, in.phi, in.c, in.g);
    std::printf("  D/h = %.4g: %s\n\n", Dh, regime);
    std::printf("Croasdale (ISO 19906, %s form)\n", two_d ? "2D" : "3D");
    row("L_c", cr.L_c, "m", "characteristic length");
    row("l_c", cr.l_c, "m", two_d ? "crack length (2D: D)" : "crack length D + pi^2 L_c / 4");
    row("xi", cr.xi, "-", "(sin a + mu cos a) / (cos a - mu sin a)");
    row("H_B", cr.H_B, "N", "breaking");
    row("H_P", cr.H_P, "N", "pushing the sheet through the rubble");
    row("H_R", cr.H_R, "N", "ride-up through the rubble");
    row("H_L", cr.H_L, "N", "lifting the rubble");
    row("H_T", cr.H_T, "N", "turning the blocks at the top");
    row("H", cr.H, "N", "total horizontal, sum / (1 - H_B / (sigma_f l_c h))");
    row("V_B", cr.V_B, "N", "vertical breaking H_B / xi");
    row("H/sh2", cr.H / sh2, "-", "H / (sigma_f h^2)");
    std::printf("\nRalston (plastic limit, IEC 61400-3; G with %s)\n",
                rho_i_in_G ? "rho_i as IceFloe" : "rho_w as ISO");
    row("G", ra.G, "-", "rho g D^2 / (4 sigma_f h)");
    row("x", ra.x, "-", "1 + (3 G + Y/2)^(-1/2), Y = 2.711");
    row("g_R", ra.g_R, "-", "(sin a + a / cos a) / ((pi/2) sin^2 a + 2 mu a cos a)");
    row("H_B", ra.H_B, "N", "breaking");
    row("W", ra.W, "N", "ride-up weight rho_i g h_r (D^2 - D_T^2) / (4 cos a)");
    row("f", ra.f, "-", "sin a + mu K(sin a) cos a");
    row("H_R", ra.H_R, "N", "ride-up");
    row("H", ra.H, "N", "total horizontal H_B + H_R");
    row("A1", ra.A1, "-", "H = [A1 sigma_f h^2 + A2 rho g h D^2");
    row("A2", ra.A2, "-", "     + A3 rho_i g h_r (D^2 - D_T^2)] A4");
    row("A3", ra.A3, "-", "");
    row("A4", ra.A4, "-", "tan a / (1 - mu g_R)");
    row("H/sh2", ra.H / sh2, "-", "H / (sigma_f h^2)");
  }

  Json j;
  j.set("program", "iso19906");
  j.set("iso_croasdale_n", cr.H);
  j.set("iso_croasdale_breaking_n", cr.H_B);
  j.set("iso_croasdale_vertical_breaking_n", cr.V_B);
  j.set("iso_ralston_n", ra.H);
  j.set("iso_ralston_breaking_n", ra.H_B);
  j.set("iso_croasdale_per_sigma_f_h2", cr.H / sh2);
  j.set("iso_ralston_per_sigma_f_h2", ra.H / sh2);
  // inputs
  j.set("ice_thickness_m", in.h);
  j.set("waterline_diameter_m", in.D);
  j.set("neck_diameter_m", in.D_T);
  j.set("cone_angle_deg", in.alpha);
  j.set("structure_friction", in.mu);
  j.set("ice_friction", in.mu_i);
  j.set("flexural_strength_pa", in.sigma_f);
  j.set("ice_modulus_pa", in.E);
  j.set("poisson_ratio", in.nu);
  j.set("ice_density_kg_m3", in.rho_i);
  j.set("water_density_kg_m3", in.rho_w);
  j.set("rubble_height_m", in.h_r);
  j.set("porosity", in.e);
  j.set("rubble_angle_deg", in.theta);
  j.set("rubble_friction_angle_deg", in.phi);
  j.set("cohesion_pa", in.c);
  j.set("gravity_m_s2", in.g);
  j.set("two_d", two_d);
  j.set("ralston_density_in_g", rho_i_in_G ? "ice" : "water");
  j.set("diameter_to_thickness", Dh);
  j.set("regime", Dh < 30 ? "narrow" : Dh > 50 ? "wide" : "transition");
  // Croasdale terms
  j.set("croasdale_char_length_m", cr.L_c);
  j.set("croasdale_crack_length_m", cr.l_c);
  j.set("croasdale_xi", cr.xi);
  j.set("croasdale_h_b_n", cr.H_B);
  j.set("croasdale_h_p_n", cr.H_P);
  j.set("croasdale_h_r_n", cr.H_R);
  j.set("croasdale_h_l_n", cr.H_L);
  j.set("croasdale_h_t_n", cr.H_T);
  j.set("croasdale_h_n", cr.H);
  j.set("croasdale_v_b_n", cr.V_B);
  // Ralston terms
  j.set("ralston_g", ra.G);
  j.set("ralston_x", ra.x);
  j.set("ralston_g_r", ra.g_R);
  j.set("ralston_h_b_n", ra.H_B);
  j.set("ralston_w_n", ra.W);
  j.set("ralston_f", ra.f);
  j.set("ralston_h_r_n", ra.H_R);
  j.set("ralston_h_n", ra.H);
  j.set("ralston_a1", ra.A1);
  j.set("ralston_a2", ra.A2);
  j.set("ralston_a3", ra.A3);
  j.set("ralston_a4", ra.A4);
  if (v > 0) {
    const auto band = icedem::iso::breaking_frequency_band(v, in.h);
    j.set("drift_speed_m_s", v);
    j.set("breaking_frequency_min_hz", band.f_min);
    j.set("breaking_frequency_max_hz", band.f_max);
    if (!quiet)
      std::printf(
          "\nBreaking frequency (IEC 61400-3 Annex E, f = v / (K h), K = 4..7): "
          "%.4g .. %.4g Hz\n",
          band.f_min, band.f_max);
  }
  if (!quiet) std::printf("\n");
  std::fflush(stdout);
  icedem::cli::finish(j, out_dir);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return icedem::cli::guarded_main("iso19906", [&] { return run(argc, argv); });
}

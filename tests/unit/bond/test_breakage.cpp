// Break criteria of bond/breakage.hpp (physics.md 2 table): tension/bending/twist/shear
// thresholds at 1 -+ 1e-9 of the closed-form loads, the Mohr-Coulomb floor, and the seeded
// strength scatter. Tolerance 1e-9 relative: each threshold is a handful of roundings away from
// its closed form, so 1e-9 separates "just below" from "just above" with a wide margin.
#include <catch2/catch.hpp>
#include <cmath>
#include <icedem/bond.hpp>
#include <icedem/bond/breakage.hpp>
#include <icedem/core/random.hpp>

using namespace icedem;

namespace {
constexpr double R = 0.05, Eb = 1e9;
const double knbar = Eb / (2 * R);  // k_n = E_b / (R_A + R_B)
const auto sec = BondSection<double>::of(R);
Approx rel(double v) { return Approx(v).epsilon(1e-9); }
}  // namespace

TEST_CASE("break thresholds of the physics.md table", "[unit][bond][breakage]") {
  const double sn = 0.6e6;
  // pure tension: F_n = sigma A
  {
    BondLoads<double> l;
    l.fn = sn * sec.area;
    CHECK(l.fn == Approx(4712.39).epsilon(1e-6));
    CHECK(l.fn / (knbar * sec.area) == Approx(6.000e-5).epsilon(1e-9));
    const TensionShear<double> c({sn, sn});
    l.fn *= 1 - 1e-9;
    CHECK_FALSE(c.check(bond_stress(sec, l, 1.0)).broken());
    l.fn *= (1 + 2e-9);
    const auto chk = c.check(bond_stress(sec, l, 1.0));
    CHECK(chk.mode == BreakMode::tensile);
    CHECK(chk.term == BreakTerm::normal_force);
    CHECK(chk.ratio == Approx(1.0).epsilon(1e-8));
  }
  // pure bending: M = sigma I / R
  {
    BondLoads<double> l;
    l.mb = Vec3<double>(0, 1, 0) * (sn * sec.inertia / R);
    CHECK(l.mb.norm() == Approx(58.905).epsilon(1e-5));
    CHECK(l.mb.norm() == rel(sn * pi * std::pow(R, 3) / 4));
    const TensionShear<double> c({sn, sn});
    l.mb *= 1 + 1e-9;
    const auto chk = c.check(bond_stress(sec, l, 1.0));
    CHECK(chk.mode == BreakMode::tensile);
    CHECK(chk.term == BreakTerm::bending);
  }
  // pure twist: M_t = tau J / R, sigma_n = 0
  {
    BondLoads<double> l;
    l.mt = sn * sec.polar / R;
    CHECK(l.mt == Approx(117.810).epsilon(1e-5));
    CHECK(l.mt == rel(sn * pi * std::pow(R, 3) / 2));
    const MohrCoulomb<double> c({sn, sn, 0.5});
    l.mt *= 1 + 1e-9;
    const auto chk = c.check(bond_stress(sec, l, 1.0));
    CHECK(chk.mode == BreakMode::shear);
    CHECK(chk.term == BreakTerm::twist);
  }
  // shear under 0.2 MPa compression, mu_b = 0.5: tau_b = 0.7 MPa, F_s = 0.7 MPa A
  {
    const MohrCoulomb<double> c({sn, sn, 0.5});
    BondLoads<double> l;
    l.fn = -0.2e6 * sec.area;
    CHECK(c.shear_strength_at(bond_stress(sec, l, 1.0).compression) == rel(0.7e6));
    l.fs = Vec3<double>(0, 0, 1) * (0.7e6 * sec.area);
    CHECK(l.fs.norm() == Approx(5497.79).epsilon(1e-6));
    l.fs *= 1 - 1e-9;
    CHECK_FALSE(c.check(bond_stress(sec, l, 1.0)).broken());
    l.fs *= 1 + 2e-9;
    const auto chk = c.check(bond_stress(sec, l, 1.0));
    CHECK(chk.mode == BreakMode::shear);
    CHECK(chk.term == BreakTerm::shear_force);
    // plain Potyondy-Cundall ignores the friction term: breaks already at 0.6 MPa
    CHECK(TensionShear<double>({sn, sn}).check(bond_stress(sec, l, 1.0)).broken());
  }
}

TEST_CASE("Mohr-Coulomb shear strength floors at zero in tension, and the literal |F_n| option",
          "[unit][breakage]") {
  const MohrCoulomb<double> c({0.6e6, 0.6e6, 0.5});
  CHECK(c.shear_strength_at(-2e6) == 0.0);  // 0.6 - 0.5 * 2 < 0 -> 0
  CHECK(c.shear_strength_at(-1e6) == rel(0.1e6));
  BondLoads<double> l;
  l.fn = -0.9e6 * sec.area;  // strong compression
  CHECK_FALSE(c.check(bond_stress(sec, l, 1.0, false)).broken());
  // the seed's literal |F_n| / A counts the compression as tension and breaks "in tension"
  const auto lit = c.check(bond_stress(sec, l, 1.0, true));
  CHECK(lit.mode == BreakMode::tensile);
  CHECK(lit.ratio == Approx(1.5));
  // moment factor beta scales the moment terms only
  BondLoads<double> m;
  m.mb = Vec3<double>(1, 0, 0) * 50.0;
  CHECK(bond_stress(sec, m, 0.5).sigma_bending == rel(0.5 * 50.0 * R / sec.inertia));
}

TEST_CASE("strength scatter: seeded, mean one, reproducible", "[unit][breakage]") {
  StrengthScatter s;
  s.kind = StrengthScatter::Kind::weibull;
  s.spread = 6;
  Rng a(3), b(3);
  double mean = 0;
  int differ = 0;
  for (int i = 0; i < 20000; ++i) {
    const double x = s.draw(a);
    differ += x != s.draw(b);
    mean += x;
  }
  CHECK(differ == 0);
  // mean of 20 000 draws of a Weibull(m = 6) scaled to mean 1: sd 0.19 -> 3 sigma = 0.004
  CHECK(mean / 20000 == Approx(1.0).margin(0.004));
  s.kind = StrengthScatter::Kind::normal;
  s.spread = 0.7;
  REQUIRE_THROWS_AS(s.validate(), InputError);
}

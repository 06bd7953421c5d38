// ParallelBond::on_break with the bond state in float (mixed precision): the update decides a
// break from its loads in double; the stored float loads may then sit a rounding below the
// strength, and the crack log must still name the failing mode.
#include <catch2/catch.hpp>
#include <icedem/bond/parallel_bond.hpp>

using namespace icedem;

namespace {
using Mixed = ParallelBond<double, MohrCoulomb<double>, float>;
using Double = ParallelBond<double, MohrCoulomb<double>>;
constexpr double r = 0.05, sn = 0.6e6, ss = 0.3e6;

template <class M>
typename M::store_type one_bond() {
  typename M::store_type st;
  field::resize(st, 1);
  st.a = {0};
  st.b = {1};
  st.intact = {1};
  st.set_section(0, r, 1e10, 4e9);
  st.L0[0] = 2 * r;
  st.fn[0] = 0;
  st.mt[0] = 0;
  st.fs.setZero();
  st.mb.setZero();
  st.n_prev.col(0) << 1, 0, 0;
  return st;
}
template <class M>
M model() {
  return M(ParallelBondParams{}, MohrCoulomb<double>({sn, ss, 0.3}));
}
}  // namespace

TEST_CASE("parallel bond, mixed precision: a break found in double keeps its mode in float",
          "[unit][bond]") {
  const double area = pi * r * r;
  const ParticleStore<double> ps;
  // F_n one part in 1e9 below the tensile strength (its float is below it too): the check on
  // the stored loads alone finds no break; the update (double, before rounding) found one
  auto st = one_bond<Mixed>();
  st.fn[0] = std::nextafter(static_cast<float>(sn * area), 0.0f);
  REQUIRE(static_cast<double>(st.fn[0]) < sn * area);
  const BondBreak bt = model<Mixed>().on_break(st, ps, 0);
  CHECK(bt.mode == BreakMode::tensile);
  CHECK(bt.term == BreakTerm::normal_force);
  CHECK(bt.ratio == Approx(1).epsilon(1e-6));  // the stored loads' own ratio, a rounding below 1
  CHECK(bt.ratio < 1);
  // the same for shear: F_s just below tau_b A (no normal stress: tau_b = sigma_b^s)
  st.fn[0] = 0;
  st.fs(1, 0) = std::nextafter(static_cast<float>(ss * area), 0.0f);
  const BondBreak bs = model<Mixed>().on_break(st, ps, 0);
  CHECK(bs.mode == BreakMode::shear);
  CHECK(bs.term == BreakTerm::shear_force);
  // double keeps the criterion as it is (no second look: its loads are the update's)
  auto sd = one_bond<Double>();
  sd.fn[0] = sn * area * (1 - 1e-9);
  CHECK(model<Double>().on_break(sd, ps, 0).mode == BreakMode::none);
}

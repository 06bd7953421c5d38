// Objectivity of the parallel bond (physics.md 1, "how to test it"): a rigid motion imposed
// kinematically -- positions turned by the exact rotation each step, v = V + w x (x - x_c), the
// same w for every sphere -- run through the bond update alone.
#include <catch2/catch.hpp>
#include <icedem/bond.hpp>
#include <icedem/packing.hpp>

using namespace icedem;

namespace {
struct Cluster {
  std::vector<Vec3<double>> X;  // reference positions
  std::vector<std::pair<index_t, index_t>> pairs;
};
Cluster cube() {
  auto pk = pack::beam<double>(0.2, 0.2, 0.2, 0.1);  // 2 x 2 x 2 spheres, 12 bonds
  Cluster c;
  c.X = pk.positions;
  c.pairs = pack::bonded_pairs(pk, 1e-6);
  return c;
}
constexpr double R = 0.05;
const double kn = 1e9 / (2 * R), ks = kn / 2.5;
const auto sec = BondSection<double>::of(R);
const double knA = kn * sec.area, ksA = ks * sec.area, ksJ = ks * sec.polar, knI = kn * sec.inertia;
// break values for sigma_b = 0.6 MPa
const double f_break = 0.6e6 * sec.area, m_break = 0.6e6 * sec.inertia / R;

struct Run {
  std::vector<BondLoads<double>> loads;
  std::vector<Vec3<double>> n_prev;
  Eigen::Matrix3d Rfinal;
};

// rotates rigidly about axis through the centroid at rate w (rad/s) while translating at V
Run spin(const Cluster& c, const Vec3<double>& axis, double w, const Vec3<double>& V, double dt,
         double revolutions, const std::vector<BondLoads<double>>& preload, double L0_offset) {
  const Vec3<double> a = axis.normalized(), omega = w * a;
  Vec3<double> Xc = Vec3<double>::Zero();
  for (const auto& x : c.X) Xc += x;
  Xc /= static_cast<double>(c.X.size());
  Run r;
  r.loads = preload;
  for (const auto& [i, j] : c.pairs)
    r.n_prev.push_back(
        (c.X[static_cast<std::size_t>(j)] - c.X[static_cast<std::size_t>(i)]).normalized());
  const auto steps = static_cast<long>(std::llround(revolutions * 2 * pi / (w * dt)));
  std::vector<Vec3<double>> x(c.X.size()), v(c.X.size());
  for (long s = 1; s <= steps; ++s) {
    const double t = static_cast<double>(s) * dt;
    const Eigen::Matrix3d Rt = Eigen::AngleAxisd(w * t, a).toRotationMatrix();
    const Vec3<double> xc = Xc + V * t;
    for (std::size_t k = 0; k < c.X.size(); ++k) {
      x[k] = xc + Rt * (c.X[k] - Xc);
      v[k] = V + omega.cross(x[k] - xc);
    }
    for (std::size_t b = 0; b < c.pairs.size(); ++b) {
      const auto [i, j] = c.pairs[b];
      const auto iu = static_cast<std::size_t>(i), ju = static_cast<std::size_t>(j);
      const BondKinematics<double> k{x[iu], x[ju], v[iu], v[ju], omega, omega, R, R};
      const auto u = parallel_bond_update<double>(k, r.loads[b], r.n_prev[b], 2 * R + L0_offset,
                                                  knA, ksA, ksJ, knI, dt);
      r.loads[b] = u.loads;
      r.n_prev[b] = u.n;
    }
    if (s == steps) r.Rfinal = Rt;
  }
  return r;
}
}  // namespace

// [heavy]: 34 s under the sanitizers for arithmetic the other bond tests run there too
TEST_CASE("unloaded bonds stay unloaded under 10 rigid revolutions (axis z and a skew axis)",
          "[property][objectivity][bond][heavy]") {
  const auto c = cube();
  REQUIRE(c.pairs.size() == 12);
  const std::vector<BondLoads<double>> zero(c.pairs.size());
  for (const Vec3<double>& axis : {Vec3<double>(0, 0, 1), Vec3<double>(1, 2, 3)}) {
    // w dt = 1e-4, 10 revolutions = 628 319 steps, with a drift V
    const auto r = spin(c, axis, 10.0, Vec3<double>(0.3, -0.2, 0.1), 1e-5, 10, zero, 0.0);
    double worst = 0;
    for (const auto& l : r.loads) {
      worst = std::max({worst, std::abs(l.fn) / f_break, l.fs.norm() / f_break,
                        std::abs(l.mt) / (2 * m_break), l.mb.norm() / m_break});
    }
    INFO("axis " << axis.transpose() << ": largest load / break value " << worst);
    CHECK(worst < 1e-9);
  }
}

TEST_CASE("pre-loaded bonds keep their magnitudes and turn with the body",
          "[property][objectivity][bond]") {
  const auto c = cube();
  // shear, bending and twist set first (perpendicular to each bond), plus a normal preload via L0
  std::vector<BondLoads<double>> pre(c.pairs.size());
  for (std::size_t b = 0; b < c.pairs.size(); ++b) {
    const Vec3<double> n = (c.X[static_cast<std::size_t>(c.pairs[b].second)] -
                            c.X[static_cast<std::size_t>(c.pairs[b].first)])
                               .normalized();
    const Vec3<double> t1 = n.unitOrthogonal(), t2 = n.cross(t1);
    pre[b].fs = 0.3 * f_break * (0.6 * t1 + 0.8 * t2);
    pre[b].mb = 0.4 * m_break * (0.8 * t1 - 0.6 * t2);
    pre[b].mt = 0.2 * m_break;
  }
  const double dL = 1e-6;  // L0 = 2R + dL: the bond is compressed by dL
  const auto r =
      spin(c, Vec3<double>(1, 2, 3), 10.0, Vec3<double>(0.3, -0.2, 0.1), 1e-5, 10, pre, dL);
  double mag = 0, dir = 0;
  for (std::size_t b = 0; b < c.pairs.size(); ++b) {
    const auto& l = r.loads[b];
    mag = std::max({mag, std::abs(l.fs.norm() / pre[b].fs.norm() - 1),
                    std::abs(l.mb.norm() / pre[b].mb.norm() - 1), std::abs(l.mt / pre[b].mt - 1),
                    std::abs(l.fn / (-knA * dL) - 1)});
    const Vec3<double> fs_exp = r.Rfinal * pre[b].fs, mb_exp = r.Rfinal * pre[b].mb;
    dir = std::max({dir, std::acos(std::min(1.0, l.fs.normalized().dot(fs_exp.normalized()))),
                    std::acos(std::min(1.0, l.mb.normalized().dot(mb_exp.normalized())))});
  }
  INFO("largest relative magnitude change " << mag << ", largest direction error " << dir
                                            << " rad");
  CHECK(mag < 1e-9);
  // physics.md: splitting a finite rotation into tilt + twist leaves ~7e-6 rad after 10
  // revolutions about a skew axis at w dt = 1e-4; the bound is 1e-4 rad
  CHECK(dir < 1e-4);
}

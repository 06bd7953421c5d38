#pragma once
// Water (physics.md 6): buoyancy of the submerged spherical cap, buoyancy of the lattice cell a
// sphere stands for (CellBuoyancy), quadratic water drag on the submerged part of a sphere
// (WaterDrag) or on the exposed faces and wet underside of its cell (CellDrag), and the floating
// equilibria used to start level ice afloat. Water = sphere buoyancy and drag; CellWater = the
// cells' (a floating sheet that behaves as a plate).
//
// Frame: the water surface is the plane z = level (default 0), gravity acts along -z. A sphere
// of radius R with centre height z has the submerged cap height
//     h_s = clamp(R - (z - level), 0, 2R)
// and the submerged volume V(h_s) = pi h_s^2 (3R - h_s) / 3 (0 above water, 4/3 pi R^3 below).
#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "../core/error.hpp"
#include "../core/types.hpp"
#include "body_forces.hpp"

namespace icedem {

namespace water {

/// Submerged cap height h_s = clamp(R - (z - level), 0, 2R) [m].
template <class S>
[[nodiscard]] inline S cap_height(S R, S z, S level) {
  return std::clamp(R - (z - level), S(0), S(2) * R);
}

/// Volume of a spherical cap of height h (0 <= h <= 2R) of a sphere of radius R [m^3].
template <class S>
[[nodiscard]] inline S cap_volume(S R, S h) {
  return S(pi) * h * h * (S(3) * R - h) / S(3);
}

/// Area of the circular segment of height h (0 <= h <= 2R) cut from a disc of radius R [m^2]:
/// the projection of the submerged cap on a vertical plane.
template <class S>
[[nodiscard]] inline S segment_area(S R, S h) {
  if (h <= S(0)) return 0;
  if (h >= S(2) * R) return S(pi) * R * R;
  const S c = R - h;  // signed distance of the chord from the centre
  const S half_chord = std::sqrt(std::max(S(0), h * (S(2) * R - h)));
  return R * R * std::acos(std::clamp(c / R, S(-1), S(1))) - c * half_chord;
}

/// Projection of the submerged cap on the horizontal plane [m^2]: the waterline disc pi a^2,
/// a^2 = h (2R - h), while the equator is dry (h <= R), the full disc pi R^2 once it is wet.
template <class S>
[[nodiscard]] inline S plan_area(S R, S h) {
  if (h <= S(0)) return 0;
  if (h >= R) return S(pi) * R * R;
  return S(pi) * h * (S(2) * R - h);
}

/// Integral of the cap volume from 0 to h: int_0^h V(t) dt = pi (R h^3 / 3 - h^4 / 12) [m^4].
template <class S>
[[nodiscard]] inline S cap_volume_integral(S R, S h) {
  const S h3 = h * h * h;
  return S(pi) * (R * h3 / S(3) - h3 * h / S(12));
}

/// Spin damping of a sphere of radius R with the wet fraction `wet` [N m]:
/// -1/2 rho_w C_r R^5 wet |omega| omega (WaterDrag, CellDrag).
template <class S>
[[nodiscard]] inline Vec3<S> spin_torque(S rho_w, S C_r, S R, S wet, const Vec3<S>& omega) {
  const S R2 = R * R;
  return (S(-0.5) * rho_w * C_r * R2 * R2 * R * wet * omega.norm()) * omega;
}

/// The explicit step limit of a quadratic drag on a sphere of mass m and radius R: the
/// relaxation rate rate_t of its translation (linearised at the speed that gave it) and that of
/// its spin drag at speed / R, rho_w C_r R^5 w / I, must both stay below 2 / dt.
inline BodyLimit drag_step(double rate_t, const char* mode, double rho_w, double C_r, double R,
                           double m, double speed) {
  const double w = speed / R, I = 0.4 * m * R * R;
  const double rate_r = rho_w * C_r * R * R * R * R * R * w / I;
  const double rate = std::max(rate_t, rate_r);
  if (!(rate > 0)) return {};
  return {2 / rate, rate_t >= rate_r ? mode : "rotational water drag"};
}

}  // namespace water

/// Buoyancy of a sphere: rho_w g V(h_s) along +z. The pressure resultant on a sphere passes
/// through its centre (the centre of buoyancy lies on the vertical through the centre and the
/// force is vertical), so it exerts no torque.
///
/// Conservative: potential(b) = rho_w g int_z^{z_top} V(z') dz', z_top = level + R (zero when
/// fully emerged), whose -d/dz is the buoyancy force. With h = h_s(z) the closed form is
///     U = rho_w g [ pi (R h^3 / 3 - h^4 / 12) + (4/3 pi R^3) max(0, level - R - z) ],
/// a quartic in h while the sphere pierces the surface, continuing linearly once it is under
/// water (U = rho_w g (4/3 pi R^3) (level - z) there).
template <class S = double>
struct Buoyancy {
  struct params {
    S water_density = 1025;                  ///< rho_w [kg/m^3]
    S g = static_cast<S>(standard_gravity);  ///< gravitational acceleration magnitude [m/s^2]
    S level = 0;                             ///< height of the water surface [m]
  };
  params p;
  static constexpr bool conservative = true;

  Buoyancy() : Buoyancy(params{}) {}
  explicit Buoyancy(const params& q) : p(q) {
    require_positive("buoyancy water_density", static_cast<double>(p.water_density));
    require_non_negative("buoyancy g", static_cast<double>(p.g));
    require_finite("buoyancy level", static_cast<double>(p.level));
  }

  /// Submerged volume of the sphere [m^3].
  [[nodiscard]] S submerged_volume(S radius, S z) const {
    return water::cap_volume(radius, water::cap_height(radius, z, p.level));
  }
  /// Vertical buoyancy force [N].
  [[nodiscard]] S force(S radius, S z) const {
    return p.water_density * p.g * submerged_volume(radius, z);
  }

  void apply(const BodyState<S>& b, Vec3<S>& f, Vec3<S>&) const {
    f.z() += force(b.radius, b.x.z());
  }
  /// The largest hydrostatic stiffness of a sphere, -dF/dz = rho_w g pi R^2 (its equator at the
  /// waterline), on the sphere alone: dt_crit = 2 sqrt(m / k).
  [[nodiscard]] BodyLimit critical_step(const BodyState<S>& b, double) const {
    const double k = static_cast<double>(p.water_density * p.g * S(pi) * b.radius * b.radius);
    if (!(k > 0)) return {};
    return {2 * std::sqrt(static_cast<double>(b.mass) / k), "buoyancy (hydrostatic stiffness)"};
  }

  /// Potential energy of the buoyancy force [J] (zero when the sphere is out of the water).
  [[nodiscard]] S potential(const BodyState<S>& b) const {
    const S R = b.radius, z = b.x.z();
    const S h = water::cap_height(R, z, p.level);
    const S below = std::max(S(0), p.level - R - z);  // depth of the top below the surface
    return p.water_density * p.g *
           (water::cap_volume_integral(R, h) + S(4.0 / 3.0 * pi) * R * R * R * below);
  }
};

/// Quadratic water drag on the submerged part of a sphere, relative to a uniform current v_w:
///     F = -1/2 rho_w C_d |u| A u,   u = v - v_w,   A = diag(A_h, A_h, A_v)
/// with the submerged projected areas
///     A_h = circular segment of height h_s of the sphere's vertical cross-section (the
///           projection of the submerged cap on a vertical plane: exact for horizontal flow),
///     A_v = pi a^2, a^2 = h_s (2R - h_s), while the equator is dry; pi R^2 once it is wet (the
///           projection of the cap on the horizontal plane: exact for vertical flow).
/// For an oblique u the area tensor combines the two per component: exact along the principal
/// directions, isotropic (pi R^2) for a fully submerged sphere, zero out of the water, continuous
/// in h_s, and always dissipative (F . u <= 0). The force acts through the centre (no torque).
///
/// Rotational drag (skin-friction torque of a spinning sphere, surface speed ~ omega R, stress
/// ~ rho_w (omega R)^2 over an area ~ R^2 with lever arm ~ R), scaled by the wet fraction:
///     T = -1/2 rho_w C_r R^5 (V_sub / V) |omega| omega.
/// C_r is a model constant, not a calibration: the default only damps spins; set it per scene.
///
/// Not modelled: added mass, wave radiation, lift. Explicit in the velocity: the drag
/// relaxation rate rho_w C_d A |u| / m must stay well below 2 / dt (it does for ice floes at
/// DEM time steps). Non-conservative: its work is booked as external work in the ledger.
template <class S = double>
struct WaterDrag {
  struct params {
    S water_density = 1025;                  ///< rho_w [kg/m^3]
    S drag_coefficient = S(0.8);             ///< C_d [-]
    S rotational_drag_coefficient = S(0.1);  ///< C_r [-]
    Vec3<S> current = Vec3<S>::Zero();       ///< water velocity v_w [m/s]
    S level = 0;                             ///< height of the water surface [m]
  };
  params p;
  static constexpr bool conservative = false;

  WaterDrag() : WaterDrag(params{}) {}
  explicit WaterDrag(const params& q) : p(q) {
    require_positive("water drag water_density", static_cast<double>(p.water_density));
    require_non_negative("water drag drag_coefficient", static_cast<double>(p.drag_coefficient));
    require_non_negative("water drag rotational_drag_coefficient",
                         static_cast<double>(p.rotational_drag_coefficient));
    for (int k = 0; k < 3; ++k)
      require_finite("water drag current", static_cast<double>(p.current[k]));
    require_finite("water drag level", static_cast<double>(p.level));
  }

  /// Drag force on a sphere of radius R at height z moving with velocity v [N].
  [[nodiscard]] Vec3<S> force(S R, S z, const Vec3<S>& v) const {
    const S h = water::cap_height(R, z, p.level);
    if (h <= S(0)) return Vec3<S>::Zero();
    const Vec3<S> u = v - p.current;
    const S k = S(-0.5) * p.water_density * p.drag_coefficient * u.norm();
    const S ah = water::segment_area(R, h), av = water::plan_area(R, h);
    return {k * ah * u.x(), k * ah * u.y(), k * av * u.z()};
  }
  /// Rotational drag torque on a sphere of radius R at height z spinning at omega [N m].
  [[nodiscard]] Vec3<S> torque(S R, S z, const Vec3<S>& omega) const {
    const S h = water::cap_height(R, z, p.level);
    if (h <= S(0)) return Vec3<S>::Zero();
    const S wet = water::cap_volume(R, h) / (S(4.0 / 3.0 * pi) * R * R * R);
    return water::spin_torque(p.water_density, p.rotational_drag_coefficient, R, wet, omega);
  }

  void apply(const BodyState<S>& b, Vec3<S>& f, Vec3<S>& t) const {
    const S z = b.x.z();
    if (water::cap_height(b.radius, z, p.level) <= S(0)) return;
    f += force(b.radius, z, b.v);
    t += torque(b.radius, z, b.omega);
  }
  /// Explicit stability of the drag of a fully submerged sphere moving at `speed` relative to
  /// the ground (plus the current) and spinning at speed / R: the relaxation rates of the
  /// linearised quadratic laws, rho_w C_d pi R^2 u / m and rho_w C_r R^5 w / I, must stay below
  /// 2 / dt.
  [[nodiscard]] BodyLimit critical_step(const BodyState<S>& b, double speed) const {
    const double R = static_cast<double>(b.radius), m = static_cast<double>(b.mass);
    const double rho = static_cast<double>(p.water_density);
    const double u = speed + static_cast<double>(p.current.norm());
    const double rate_t = rho * static_cast<double>(p.drag_coefficient) * pi * R * R * u / m;
    return water::drag_step(rate_t, "water drag", rho,
                            static_cast<double>(p.rotational_drag_coefficient), R, m, speed);
  }
  [[nodiscard]] S potential(const BodyState<S>&) const { return 0; }
};

/// Buoyancy of the cell a sphere stands for (physics.md 6: "a sphere stands for its cell"): the
/// water displaced by a vertical prism of plan area A_c and height H_c centred on the sphere,
///     F = rho_w g A_c s,   s = clamp(level - (z - H_c / 2), 0, H_c)   (along +z, no torque).
/// Prisms of one lattice column tile it exactly, so a sheet of such cells has the hydrostatic
/// stiffness rho_w g per unit plan area and, with masses rho_i A_c H_c, the draft
/// rho_i H / rho_w of its thickness H, whatever the packing and the particle size; spheres with
/// the plain Buoyancy above give a sheet a solid fraction (pi / 6 for simple cubic) of both.
/// A_c and H_c: pack::cell(lattice, d) for the lattice's own cell, or H_c = h / layers for a
/// sheet of ice thickness h.
///
/// Conservative: potential U = rho_w g A_c [s^2 / 2 + H_c max(0, level - z - H_c / 2)], zero
/// out of the water, continuous, -dU/dz = F.
template <class S = double>
struct CellBuoyancy {
  struct params {
    S water_density = 1025;                  ///< rho_w [kg/m^3]
    S g = static_cast<S>(standard_gravity);  ///< gravitational acceleration magnitude [m/s^2]
    S level = 0;                             ///< height of the water surface [m]
    S plan_area = 0;                         ///< A_c, the cell's horizontal area [m^2]
    S height = 0;                            ///< H_c, the cell's height [m]
  };
  params p;
  static constexpr bool conservative = true;

  explicit CellBuoyancy(const params& q) : p(q) {
    require_positive("cell buoyancy water_density", static_cast<double>(p.water_density));
    require_non_negative("cell buoyancy g", static_cast<double>(p.g));
    require_finite("cell buoyancy level", static_cast<double>(p.level));
    require_positive("cell buoyancy plan_area", static_cast<double>(p.plan_area));
    require_positive("cell buoyancy height", static_cast<double>(p.height));
  }

  /// Submerged height of the prism centred at height z [m].
  [[nodiscard]] S submerged_height(S z) const {
    return std::clamp(p.level - (z - S(0.5) * p.height), S(0), p.height);
  }
  /// Vertical buoyancy force [N].
  [[nodiscard]] S force(S z) const {
    return p.water_density * p.g * p.plan_area * submerged_height(z);
  }
  void apply(const BodyState<S>& b, Vec3<S>& f, Vec3<S>&) const { f.z() += force(b.x.z()); }
  /// The hydrostatic stiffness rho_w g A_c on the particle's mass: dt_crit = 2 sqrt(m / k).
  [[nodiscard]] BodyLimit critical_step(const BodyState<S>& b, double) const {
    const double k = static_cast<double>(p.water_density * p.g * p.plan_area);
    if (!(k > 0)) return {};
    return {2 * std::sqrt(static_cast<double>(b.mass) / k),
            "cell buoyancy (hydrostatic stiffness)"};
  }
  /// Potential energy of the buoyancy force [J] (zero when the prism is out of the water).
  [[nodiscard]] S potential(const BodyState<S>& b) const {
    const S z = b.x.z(), s = submerged_height(z);
    const S below = std::max(S(0), p.level - z - S(0.5) * p.height);
    return p.water_density * p.g * p.plan_area * (S(0.5) * s * s + p.height * below);
  }
};

/// Water drag on the cells of a floating sheet (physics.md 6, "Drag"): skin friction on the
/// wetted underside and form drag on the faces exposed to the relative flow, so that an intact
/// sheet feels the drag of a plate, not of thousands of balls, whatever the particle size:
///   skin friction (a cell whose underside is exposed and wet):
///       F_h = -1/2 rho_w C_w A_c |u_h| u_h                       (u_h: horizontal part of u)
///   form drag on each exposed face whose outward normal n faces the flow (u . n > 0):
///       F = -1/2 rho_w C_d A_f (u . n)^2 n,  A_f = face width x submerged height of the cell
///       (vertical faces), A_c (the underside while wet, the top once the cell is under water)
///   spin damping of the sphere itself, as WaterDrag's, on the wet fraction of the cell.
/// u = v - v_w relative to a uniform current. The cell is the prism of plan area A_c and height
/// H_c centred on the sphere (CellBuoyancy's); its submerged height s = clamp(level - (z -
/// H_c / 2), 0, H_c). Face widths face_x, face_y: pack::cell() (the edge length per exposed
/// sphere of the lattice, so that a straight edge of length W exposes W x draft).
///
/// Which faces are exposed comes from the bond list (topology(), called by the simulation when
/// bonds are made or break and at every neighbour-list rebuild): a face is covered while an
/// intact bond points within acos(0.6) = 53 deg of its outward normal. A crack face, a free
/// edge, a piece's front and underside are exposed; a particle the list does not reach (an
/// unbonded scene) has every face exposed. Broken pieces pressed together are not shadowed
/// (their fronts are exposed); nor are pieces in another's wake.
///
/// Every term is dissipative (F . u <= 0). Not modelled: added mass, wave radiation, lift,
/// suction on the lee faces. Non-conservative: its work is booked as external work.
template <class S = double>
struct CellDrag {
  struct params {
    S water_density = 1025;                  ///< rho_w [kg/m^3]
    S skin_friction_coefficient = S(0.004);  ///< C_w on the wetted plan area [-]
    S drag_coefficient = S(0.8);             ///< C_d of an exposed face [-]
    S rotational_drag_coefficient = S(0.1);  ///< C_r [-]
    Vec3<S> current = Vec3<S>::Zero();       ///< water velocity v_w [m/s]
    S level = 0;                             ///< height of the water surface [m]
    S plan_area = 0;                         ///< A_c [m^2]
    S height = 0;                            ///< H_c [m]
    S face_x = 0;                            ///< width of a face normal to x [m]
    S face_y = 0;                            ///< width of a face normal to y [m]
  };
  /// Face bits: +x, -x, +y, -y, top (+z), underside (-z).
  enum Face : std::uint8_t { px = 1, mx = 2, py = 4, my = 8, top = 16, bottom = 32, all = 63 };
  /// A bond covers a face when its direction's component along the face normal is at least this.
  static constexpr double cover_cosine = 0.6;

  params p;
  std::vector<std::uint8_t> faces;  ///< exposed faces per particle (topology())
  static constexpr bool conservative = false;

  explicit CellDrag(const params& q) : p(q) {
    require_positive("cell drag water_density", static_cast<double>(p.water_density));
    require_non_negative("cell drag skin_friction_coefficient",
                         static_cast<double>(p.skin_friction_coefficient));
    require_non_negative("cell drag drag_coefficient", static_cast<double>(p.drag_coefficient));
    require_non_negative("cell drag rotational_drag_coefficient",
                         static_cast<double>(p.rotational_drag_coefficient));
    for (int k = 0; k < 3; ++k)
      require_finite("cell drag current", static_cast<double>(p.current[k]));
    require_finite("cell drag level", static_cast<double>(p.level));
    require_positive("cell drag plan_area", static_cast<double>(p.plan_area));
    require_positive("cell drag height", static_cast<double>(p.height));
    require_positive("cell drag face_x", static_cast<double>(p.face_x));
    require_positive("cell drag face_y", static_cast<double>(p.face_y));
  }

  /// The exposed faces of particle i (all of them for one the bond list did not reach).
  [[nodiscard]] std::uint8_t exposed(index_t i) const {
    return static_cast<std::size_t>(i) < faces.size() ? faces[static_cast<std::size_t>(i)]
                                                      : std::uint8_t{all};
  }
  /// Exposed faces from the intact bonds at positions x (3 x n).
  template <class X>
  void topology(const X& x, const BondListView& bonds) {
    faces.assign(static_cast<std::size_t>(x.cols()), std::uint8_t{all});
    const S c = static_cast<S>(cover_cosine);
    auto cover = [&](index_t i, const Vec3<S>& n) {
      std::uint8_t m = 0;
      if (n.x() >= c) m |= px;
      if (-n.x() >= c) m |= mx;
      if (n.y() >= c) m |= py;
      if (-n.y() >= c) m |= my;
      if (n.z() >= c) m |= top;
      if (-n.z() >= c) m |= bottom;
      faces[static_cast<std::size_t>(i)] &= static_cast<std::uint8_t>(~m);
    };
    for (std::size_t k = 0; k < bonds.size; ++k) {
      if (!bonds.intact[k]) continue;
      const index_t a = bonds.a[k], b = bonds.b[k];
      const Vec3<S> d = x.col(b) - x.col(a);
      const S L = d.norm();
      if (!(L > S(0))) continue;
      cover(a, d / L);
      cover(b, -d / L);
    }
  }

  /// Submerged height of particle's cell centred at height z [m].
  [[nodiscard]] S submerged_height(S z) const {
    return std::clamp(p.level - (z - S(0.5) * p.height), S(0), p.height);
  }
  /// Drag force on a cell at height z moving at v with the exposed faces `ex` [N].
  [[nodiscard]] Vec3<S> force(S z, const Vec3<S>& v, std::uint8_t ex) const {
    const S s = submerged_height(z);
    if (s <= S(0)) return Vec3<S>::Zero();
    const Vec3<S> u = v - p.current;
    const S q = S(0.5) * p.water_density;
    Vec3<S> f = Vec3<S>::Zero();
    if (ex & bottom) {  // the wet underside: skin friction
      const S uh = std::sqrt(u.x() * u.x() + u.y() * u.y());
      const S k = -q * p.skin_friction_coefficient * p.plan_area * uh;
      f.x() += k * u.x();
      f.y() += k * u.y();
    }
    const S kd = q * p.drag_coefficient;
    const S ax = kd * p.face_x * s, ay = kd * p.face_y * s;
    if ((u.x() > S(0) && (ex & px)) || (u.x() < S(0) && (ex & mx)))
      f.x() -= ax * std::abs(u.x()) * u.x();
    if ((u.y() > S(0) && (ex & py)) || (u.y() < S(0) && (ex & my)))
      f.y() -= ay * std::abs(u.y()) * u.y();
    // the underside pushes water down; the top pushes it up once the cell is under water
    if ((u.z() < S(0) && (ex & bottom)) || (u.z() > S(0) && (ex & top) && s >= p.height))
      f.z() -= kd * p.plan_area * std::abs(u.z()) * u.z();
    return f;
  }
  /// Spin damping of the sphere, on the wet fraction of its cell [N m].
  [[nodiscard]] Vec3<S> torque(S R, S z, const Vec3<S>& omega) const {
    return water::spin_torque(p.water_density, p.rotational_drag_coefficient, R,
                              submerged_height(z) / p.height, omega);
  }
  void apply(const BodyState<S>& b, Vec3<S>& f, Vec3<S>& t) const {
    const S z = b.x.z();
    if (submerged_height(z) <= S(0)) return;
    f += force(z, b.v, exposed(b.index));
    t += torque(b.radius, z, b.omega);
  }
  /// Explicit stability: the relaxation rates of the linearised quadratic laws on a fully wet,
  /// fully exposed cell at `speed` relative to the ground (plus the current), and of the spin
  /// at speed / R, must stay below 2 / dt.
  [[nodiscard]] BodyLimit critical_step(const BodyState<S>& b, double speed) const {
    const double m = static_cast<double>(b.mass), R = static_cast<double>(b.radius);
    const double rho = static_cast<double>(p.water_density);
    const double u = speed + static_cast<double>(p.current.norm());
    const double Ac = static_cast<double>(p.plan_area), H = static_cast<double>(p.height);
    const double face =
        std::max({Ac, static_cast<double>(p.face_x) * H, static_cast<double>(p.face_y) * H});
    const double rate_t = rho *
                          (static_cast<double>(p.drag_coefficient) * face +
                           static_cast<double>(p.skin_friction_coefficient) * Ac) *
                          u / m;
    return water::drag_step(rate_t, "cell drag", rho,
                            static_cast<double>(p.rotational_drag_coefficient), R, m, speed);
  }
  [[nodiscard]] S potential(const BodyState<S>&) const { return 0; }
};

/// Gravity, buoyancy and drag of one body of water.
template <class S = double>
using Water = BodyForces<S, Gravity<S>, Buoyancy<S>, WaterDrag<S>>;

/// Everything make_water needs; one density, one g and one level shared by all three forces.
template <class S = double>
struct WaterParams {
  S water_density = 1025;                  ///< rho_w [kg/m^3]
  S g = static_cast<S>(standard_gravity);  ///< [m/s^2], acting along -z
  S level = 0;                             ///< water surface height [m]
  S drag_coefficient = S(0.8);             ///< C_d [-]
  S rotational_drag_coefficient = S(0.1);  ///< C_r [-]
  Vec3<S> current = Vec3<S>::Zero();       ///< water velocity [m/s]
  S skin_friction_coefficient = S(0.004);  ///< C_w of CellDrag [-] (unused by WaterDrag)
};

/// Gravity, and the buoyancy and drag of the lattice cells a floating sheet's spheres stand
/// for (physics.md 6): a sheet with the mass, draft, hydrostatic stiffness and drag of a plate.
template <class S = double>
using CellWater = BodyForces<S, Gravity<S>, CellBuoyancy<S>, CellDrag<S>>;

/// Consistent gravity + buoyancy + drag (validated by each force's constructor).
template <class S = double>
[[nodiscard]] Water<S> make_water(const WaterParams<S>& w = {}) {
  require_non_negative("water g", static_cast<double>(w.g));
  Gravity<S> grav;
  grav.g = Vec3<S>(0, 0, -w.g);
  return Water<S>(grav, Buoyancy<S>({w.water_density, w.g, w.level}),
                  WaterDrag<S>({w.water_density, w.drag_coefficient, w.rotational_drag_coefficient,
                                w.current, w.level}));
}

/// Consistent gravity + cell buoyancy + cell drag for cells of plan area A_c, height H_c and
/// face widths (pack::sheet_cell), with the skin-friction coefficient C_w.
template <class S = double>
[[nodiscard]] CellWater<S> make_cell_water(const WaterParams<S>& w, S plan_area, S height, S face_x,
                                           S face_y) {
  require_non_negative("water g", static_cast<double>(w.g));
  Gravity<S> grav;
  grav.g = Vec3<S>(0, 0, -w.g);
  typename CellDrag<S>::params dp;
  dp.water_density = w.water_density;
  dp.skin_friction_coefficient = w.skin_friction_coefficient;
  dp.drag_coefficient = w.drag_coefficient;
  dp.rotational_drag_coefficient = w.rotational_drag_coefficient;
  dp.current = w.current;
  dp.level = w.level;
  dp.plan_area = plan_area;
  dp.height = height;
  dp.face_x = face_x;
  dp.face_y = face_y;
  return CellWater<S>(grav, CellBuoyancy<S>({w.water_density, w.g, w.level, plan_area, height}),
                      CellDrag<S>(dp));
}

/// Draft of a floating sheet of thickness h [m]: h rho_i / rho_w (Archimedes); the sheet's
/// bottom sits this far below the water surface. Requires rho_i < rho_w (it floats).
template <std::floating_point S>
[[nodiscard]] S floating_draft(S thickness, S rho_i, S rho_w) {
  require_positive("floating_draft thickness", static_cast<double>(thickness));
  require_positive("floating_draft rho_i", static_cast<double>(rho_i));
  require_positive("floating_draft rho_w", static_cast<double>(rho_w));
  require(rho_i < rho_w, "floating_draft rho_i", static_cast<double>(rho_i),
          "< rho_w (a denser sheet does not float)");
  return thickness * rho_i / rho_w;
}

/// Equilibrium height of a floating sphere's centre above the water surface [m] (negative when
/// more than half is under water): V(h_s) = (rho_s / rho_w) 4/3 pi R^3, solved by bisection on
/// h_s in [0, 2R] (V is increasing) to the resolution of double; returns R - h_s.
template <std::floating_point S>
[[nodiscard]] S sphere_floating_height(S radius, S rho_s, S rho_w) {
  require_positive("sphere_floating_height radius", static_cast<double>(radius));
  require_positive("sphere_floating_height rho_s", static_cast<double>(rho_s));
  require_positive("sphere_floating_height rho_w", static_cast<double>(rho_w));
  require(rho_s < rho_w, "sphere_floating_height rho_s", static_cast<double>(rho_s),
          "< rho_w (a denser sphere sinks)");
  const double R = static_cast<double>(radius);
  const double target =
      static_cast<double>(rho_s) / static_cast<double>(rho_w) * (4.0 / 3.0 * pi) * R * R * R;
  double lo = 0, hi = 2 * R;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;  // the bracket cannot shrink further
    (water::cap_volume(R, mid) < target ? lo : hi) = mid;
  }
  return static_cast<S>(R - 0.5 * (lo + hi));
}

static_assert(BodyForcePolicy<Buoyancy<double>, double>);
static_assert(BodyForcePolicy<WaterDrag<double>, double>);
static_assert(BodyForcePolicy<Water<double>, double>);
static_assert(BodyForcePolicy<Water<float>, float>);
static_assert(BodyForcePolicy<CellWater<double>, double>);

}  // namespace icedem

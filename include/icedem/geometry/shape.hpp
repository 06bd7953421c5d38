#pragma once
// The shape contract of a structure: a closest-point query on a rigid solid. Any type that
// satisfies it can be a structure (add_structure); the analytic shapes of primitives.hpp and
// profile.hpp do.
#include <concepts>

#include "../core/types.hpp"
#include "primitives.hpp"

namespace icedem::geom {

/// A rigid solid: closest(p) gives the signed distance of p from the surface (> 0 outside), the
/// nearest surface point and the unit outward normal there, in the body's own frame (the
/// structure's displacement is applied outside); validate() throws InputError on a bad shape.
template <class G, class S>
concept ShapeFor = std::copy_constructible<G> && requires(const G& g, const Vec3<S>& p) {
  { g.closest(p) } -> std::same_as<SurfacePoint<S>>;
  g.validate();
};

}  // namespace icedem::geom

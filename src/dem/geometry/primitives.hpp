#pragma once
/// Analytic walls: an infinite plane, a finite disc, an inner cylinder wall. Each returns the
/// contact of a sphere with it (contact point, unit normal towards the sphere, overlap), in the
/// wall's current (world) position. Pure functions; no state.
#include <optional>

#include "core/vec3.hpp"

namespace ft4dem::dem {

struct WallContact {
  Vec3 point{};
  Vec3 normal{};         ///< unit, from the wall towards the sphere centre
  double overlap = 0.0;  ///< m, > 0 in contact
};

/// Plane through `point` with unit `normal`; particles live on the normal's side.
std::optional<WallContact> plane_contact(const Vec3& point, const Vec3& normal, const Vec3& center,
                                         double radius);
/// Disc of `disc_radius` about `point` in the plane of unit `normal` (e.g. a vessel base):
/// the face contact where the sphere's projection falls inside, the rim contact near the edge.
std::optional<WallContact> disc_contact(const Vec3& point, const Vec3& normal, double disc_radius,
                                        const Vec3& center, double radius);
/// Inner wall of a cylinder (axis through `point` along unit `axis`, radius `cyl_radius`,
/// particles inside), between axial coordinates `z_lo` and `z_hi` measured along `axis` from
/// `point` (use +-infinity for an endless wall).
std::optional<WallContact> cylinder_inner_contact(const Vec3& point, const Vec3& axis,
                                                  double cyl_radius, double z_lo, double z_hi,
                                                  const Vec3& center, double radius);

}  // namespace ft4dem::dem

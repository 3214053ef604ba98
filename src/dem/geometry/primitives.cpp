#include "dem/geometry/primitives.hpp"

#include <cmath>

namespace ft4dem::dem {

std::optional<WallContact> plane_contact(const Vec3& point, const Vec3& normal, const Vec3& center,
                                         double radius) {
  const double dist = dot(center - point, normal);
  if (dist >= radius) return std::nullopt;
  return WallContact{center - normal * dist, normal, radius - dist};
}

std::optional<WallContact> disc_contact(const Vec3& point, const Vec3& normal, double disc_radius,
                                        const Vec3& center, double radius) {
  const Vec3 rel = center - point;
  const double h = dot(rel, normal);
  // One-sided like the plane: a sphere on the normal's side (or pushed through the face by
  // less than its radius) touches the face; the far side is not a contact surface.
  if (h >= radius || h <= -radius) return std::nullopt;
  const Vec3 in_plane = rel - normal * h;
  const double rho = norm(in_plane);
  if (rho <= disc_radius) return WallContact{center - normal * h, normal, radius - h};
  // Rim contact: the closest point is on the circular edge.
  const Vec3 radial = in_plane / rho;
  const Vec3 q = point + radial * disc_radius;
  const Vec3 d = center - q;
  const double dist = norm(d);
  if (dist >= radius) return std::nullopt;
  return WallContact{q, dist > 0.0 ? d / dist : normal, radius - dist};
}

std::optional<WallContact> cylinder_inner_contact(const Vec3& point, const Vec3& axis,
                                                  double cyl_radius, double z_lo, double z_hi,
                                                  const Vec3& center, double radius) {
  const Vec3 rel = center - point;
  const double h = dot(rel, axis);
  const Vec3 radial_vec = rel - axis * h;
  const double rho = norm(radial_vec);
  // On the axis every direction is as close: pick one perpendicular to the axis. Computed only
  // once a contact is possible (most calls are for a sphere near the wall but not touching it).
  auto radial_unit = [&] {
    return rho > 0.0 ? radial_vec / rho
                     : normalized(std::abs(axis.x) < 0.9 ? cross(axis, Vec3{1, 0, 0})
                                                         : cross(axis, Vec3{0, 1, 0}));
  };
  if (h >= z_lo && h <= z_hi) {
    const double overlap = radius - (cyl_radius - rho);
    if (overlap <= 0.0) return std::nullopt;
    const Vec3 radial = radial_unit();
    return WallContact{point + axis * h + radial * cyl_radius, -radial, overlap};
  }
  const Vec3 radial = radial_unit();
  // Beyond an end: the closest point is on that end's rim circle.
  const double h_end = h < z_lo ? z_lo : z_hi;
  const Vec3 q = point + axis * h_end + radial * cyl_radius;
  const Vec3 d = center - q;
  const double dist = norm(d);
  if (dist >= radius) return std::nullopt;
  return WallContact{q, dist > 0.0 ? d / dist : -radial, radius - dist};
}

}  // namespace ft4dem::dem

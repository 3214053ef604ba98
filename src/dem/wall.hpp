#pragma once
/// Walls and rigid bodies: planes, discs, inner cylinders and triangle meshes, each a contact
/// partner of infinite radius and mass, with prescribed motion as a function of time.
/// Geometry is stored in the body frame; world = origin(t) + R(angle(t)) * body.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/vec3.hpp"
#include "dem/geometry/mesh_grid.hpp"
#include "dem/geometry/triangle_mesh.hpp"

namespace ft4dem::dem {

enum class WallType { plane, disc, cylinder, mesh };

/// Prescribed motion: constant linear velocity and angular velocity about the body axis over
/// each time segment [t_begin, t_end); at rest outside the segments.
struct MotionSegment {
  double t_begin = 0.0, t_end = 0.0;  ///< s
  Vec3 velocity{};                    ///< m/s
  double angular_velocity = 0.0;      ///< rad/s about the body axis (right-handed)
};

struct Motion {
  Vec3 origin0{};                ///< body origin at t = 0 (world), m
  Vec3 axis{0.0, 0.0, 1.0};      ///< unit rotation axis (fixed in world and body)
  std::vector<MotionSegment> segments;

  bool moves() const { return !segments.empty(); }
  /// Origin (m) and angle (rad) at time t, integrated exactly over the segments.
  void pose(double t, Vec3& origin, double& angle) const {
    origin = origin0;
    angle = 0.0;
    for (const auto& s : segments) {
      const double a = std::max(s.t_begin, std::min(t, s.t_end)) - s.t_begin;
      if (a <= 0.0) continue;
      origin += s.velocity * a;
      angle += s.angular_velocity * a;
    }
  }
  /// Linear velocity (m/s) and angular velocity (rad/s) at time t.
  void rates(double t, Vec3& velocity, double& angular_velocity) const {
    velocity = {};
    angular_velocity = 0.0;
    for (const auto& s : segments)
      if (t >= s.t_begin && t < s.t_end) {
        velocity += s.velocity;
        angular_velocity += s.angular_velocity;
      }
  }
};

/// Load control (a servo): instead of following prescribed segments, the wall translates along
/// `direction` at a speed set after every force evaluation from the load on it. With
///   F = -(load . direction)   (the particles' push against the way it moves),
///   e = target_force - F,
///   I += e dt / integral_time while |e| < band * target_force, |I| <= band * target_force,
///   v = max_speed * clamp((e + I) / (band * target_force), -1, 1),
/// it approaches at max_speed, slows linearly once within band * target_force, backs off when
/// pressed harder than the target, and the integral term removes the lag a creeping bed would
/// leave (a proportional law alone holds a bed that creeps at v_c short of its target by
/// v_c band / max_speed). integral_time = 0: proportional only. A stress target is
/// target_force = stress * area. Rotation follows the prescribed motion (its segments' angular
/// velocity) plus `spin`, which the driver may change at any step (a shear head); the segments'
/// linear velocity must be zero. Works for any wall type.
struct LoadControl {
  bool active = false;
  Vec3 direction{0.0, 0.0, -1.0};  ///< unit: the way the wall moves to press harder
  double target_force = 0.0;       ///< N, > 0
  double max_speed = 0.0;          ///< m/s, > 0
  double band = 0.5;               ///< of target_force, in (0, 1]
  double integral_time = 0.0;      ///< s, >= 0 (0 = no integral term)
  // State (checkpointed with the simulation).
  double spin = 0.0;               ///< rad/s about motion.axis, set by whoever drives the wall
                                   ///< (a shear head turned while its load is controlled)
  double turned = 0.0;             ///< rad: the spin's rotation so far
  Vec3 offset{};                   ///< m: the controller's translation so far
  double speed = 0.0;              ///< m/s along direction, from the last force evaluation
  double integral = 0.0;           ///< N: the integral term I
  /// Sets the speed for the next step from the force F (N) pushing back against `direction`.
  void update(double force, double dt) {
    const double e = target_force - force, b = band * target_force;
    if (integral_time > 0.0 && std::fabs(e) < b)
      integral = std::max(-b, std::min(b, integral + e * dt / integral_time));
    speed = max_speed * std::max(-1.0, std::min(1.0, (e + integral) / b));
  }
};

struct Wall {
  std::string name;
  WallType type = WallType::plane;
  int material = 0;
  // Body-frame geometry (relative to the body origin).
  Vec3 point{};                   ///< plane/disc point or cylinder axis point, m
  Vec3 normal{0.0, 0.0, 1.0};     ///< plane/disc normal or cylinder axis, unit
  double radius = 0.0;            ///< disc or cylinder radius, m
  double z_lo = -1e300, z_hi = 1e300;  ///< cylinder axial limits from `point`, m
  TriangleMesh mesh;              ///< body frame
  MeshGrid grid;
  double mesh_reach = 0.0;        ///< largest distance of a mesh vertex from the axis, m
  Motion motion;
  LoadControl control;

  /// Whether the wall can move (prescribed segments or load control).
  bool moves() const { return motion.moves() || control.active; }

  // Current pose (updated each step by the simulation).
  Vec3 origin{};
  double angle = 0.0;
  Vec3 velocity{};
  double angular_velocity = 0.0;
  double cos_angle = 1.0, sin_angle = 0.0;

  void set_pose(double t) {
    motion.pose(t, origin, angle);
    motion.rates(t, velocity, angular_velocity);
    if (control.active) {
      origin += control.offset;
      velocity += control.direction * control.speed;
      angle += control.turned;
      angular_velocity += control.spin;
    }
    cos_angle = std::cos(angle);
    sin_angle = std::sin(angle);
  }
  Vec3 to_body(const Vec3& p) const { return turned(p - origin, -sin_angle); }
  Vec3 to_world(const Vec3& p) const { return origin + turned(p, sin_angle); }
  Vec3 dir_to_world(const Vec3& d) const { return turned(d, sin_angle); }
  /// rotate_cs(v, motion.axis, cos_angle, s). At angle 0 (cos 1, sin 0: a wall that does not
  /// turn) the formula adds only zeros to each component, so a vector none of whose components
  /// is zero comes out as it went in: it is returned without the arithmetic, the same bits.
  Vec3 turned(const Vec3& v, double s) const {
    if (cos_angle == 1.0 && s == 0.0 && v.x != 0.0 && v.y != 0.0 && v.z != 0.0) return v;
    return rotate_cs(v, motion.axis, cos_angle, s);
  }
  /// Velocity of the body at world point p.
  Vec3 velocity_at(const Vec3& p) const {
    return velocity + cross(motion.axis * angular_velocity, p - origin);
  }
};

/// Force and torque on a wall, summed at the contact points; torque about the body origin.
struct WallLoad {
  Vec3 force{};   ///< N
  Vec3 torque{};  ///< N m, about the wall's origin
};

}  // namespace ft4dem::dem

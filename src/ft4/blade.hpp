#pragma once
/// The FT4 48 mm two-bladed twisted blade on its 7 mm shaft, generated as a closed triangle mesh
/// from parameters, and measurements (span, sections, tip axial extent, swept volume) that work
/// on any blade mesh, so that the same functions measure a user's or the reference STL.
///
/// Frame (see docs/blade.md): metres, axis +z, the blade's mid-plane at z = 0 on the axis, the
/// arms along +-x, the shaft rising to z = shaft_top. Twist handedness: on the +x arm the edge
/// at +y is the higher one, so that turning anticlockwise seen from above (omega_z > 0, the
/// down BFE stroke) the leading face looks forwards and down and pushes powder down (bulldozes);
/// turning clockwise (conditioning, the up SE stroke) the same face lifts powder and slices.
#include <array>
#include <vector>

#include "dem/geometry/triangle_mesh.hpp"

namespace ft4dem::ft4 {

struct BladeParams {
  double diameter = 0.048;    ///< m, tip to tip
  double thickness = 0.0007;  ///< m, plate thickness
  /// Chord (width of the blade section cut at constant radius), m: a parabola in the radius with
  /// its minimum `chord_min` at `chord_min_radius`, reaching `chord_tip` at the tip (the
  /// reference reconstruction measures 9.6 mm at r = 6 mm, 8.4 mm at 14 mm, 10 mm at the tip).
  double chord_min = 0.0084;
  double chord_min_radius = 0.014;
  double chord_tip = 0.0100;
  /// Pitch from the horizontal of the section in the plane x = r (the plane through the radius,
  /// perpendicular to the arm) against r: {r m, pitch deg}, joined by a monotone cubic
  /// (Fritsch-Carlson), held constant beyond the first and last entries. The defaults are the
  /// reference reconstruction's plane sections; measured instead on cylinders r = const (where
  /// the chord's ends sit at smaller x and so at lower pitch) the same blade reads about 1, 17,
  /// 34, 50, 63 deg at r = 7, 11, 15, 19, 23 mm, the figures of the reference's README.
  std::vector<std::array<double, 2>> pitch_table_deg = {
      {0.0050, 0.0},  {0.0065, 4.0},  {0.0080, 9.0},  {0.0110, 20.0},
      {0.0150, 35.8}, {0.0190, 51.2}, {0.0230, 64.2}, {0.0240, 67.5}};
  double shaft_diameter = 0.007;  ///< m
  double shaft_bottom = -0.0026;  ///< m, the shaft's lower end (it shows below the hub)
  double shaft_top = 0.100;       ///< m, where the mesh of the shaft ends
  double hub_diameter = 0.010;    ///< m; 0 for no hub
  double hub_bottom = -0.00135;   ///< m
  double hub_top = 0.00485;       ///< m
  int radial_stations = 16;       ///< sections per arm (hub to tip)
  int chord_points = 4;           ///< intervals across the chord on each face
  int circle_segments = 24;       ///< around the shaft and the hub

  /// About 10,000 triangles, like the reference STL.
  static BladeParams fine();
  /// Chord (m) and pitch (rad) at radius r (m).
  double chord_at(double r) const;
  double pitch_at(double r) const;
};

/// The blade as one mesh of closed shells (twisted plate, hub, shaft; each shell closed and
/// outward-oriented, the plate passing through hub and shaft). Throws InputError for
/// inconsistent parameters.
dem::TriangleMesh make_blade(const BladeParams& params = {});

/// Angle (rad) in the xy-plane of the blade's long axis, from the area-weighted second moments
/// of the surface; in [-pi/2, pi/2).
double blade_axis_angle(const dem::TriangleMesh& mesh);

/// Tip-to-tip extent along the blade's long axis, m.
double blade_span(const dem::TriangleMesh& mesh);

/// The blade cut by the plane at distance `s` along the long axis (s > 0: the arm along the axis
/// direction d, s < 0 the other one), in that plane's coordinates: t = z x d (the direction the
/// section moves when the blade turns anticlockwise seen from above) and z.
struct BladeSection {
  double pitch = 0.0;         ///< rad, principal direction of the section from the horizontal;
                              ///< > 0 when the edge ahead (towards +t) is the higher one
  double chord = 0.0;         ///< m, extent along the principal direction
  double thickness = 0.0;     ///< m, extent across it
  double axial_extent = 0.0;  ///< m, z max - z min
  double center_z = 0.0;      ///< m, perimeter centroid height
  int segments = 0;           ///< cut segments found (0: the plane misses the mesh)
};
BladeSection measure_section(const dem::TriangleMesh& mesh, double s);

/// Axial (z) extent of the blade tips, m: of the vertices within `band` of each tip along the
/// long axis, averaged over the two tips.
double tip_axial_extent(const dem::TriangleMesh& mesh, double band = 2.5e-4);

/// Volume (m^3) of revolution swept by the mesh over one turn about the z axis, i.e. of the set
/// of (r, z) that the solid occupies at some angle, counted within r_lo <= r <= r_hi and
/// z_lo <= z <= z_hi on a raster of square cells of side `cell` (m). Every cell the surface
/// touches counts whole (the estimate is high by about half a cell along the outline), and
/// cells enclosed by the surface are found by a ray winding-number test.
double swept_volume(const dem::TriangleMesh& mesh, double r_lo, double r_hi, double z_lo, double z_hi,
                    double cell);

}  // namespace ft4dem::ft4

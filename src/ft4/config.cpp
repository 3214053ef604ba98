#include "ft4/config.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>

#include "core/memory.hpp"
#include "core/trace_phase.hpp"
#include "dem/scene.hpp"
#include "ft4/bed_prep.hpp"
#include "io/config.hpp"

namespace ft4dem::ft4 {

int Ft4Config::material_index(const std::string& name) const {
  for (std::size_t k = 0; k < materials.size(); ++k)
    if (materials[k].name == name) return static_cast<int>(k);
  return -1;
}

std::string Ft4Config::resolve_path(const std::string& path) const {
  const std::filesystem::path p(path);
  if (p.is_absolute()) return path;
  const std::filesystem::path dir =
      base_dir.empty() ? std::filesystem::path(file).parent_path() : std::filesystem::path(base_dir);
  return (dir / p).string();
}

std::vector<Stage> stability_vfr_stages(const Ft4Config& c) {
  std::vector<Stage> out;
  const double h = c.helix_angle_deg;
  const int n = c.stability_tests;
  auto test = [&](int t, double v) {
    const std::string k = std::to_string(t);
    if (c.conditioning) {
      out.push_back({"condition_" + k + "_down", -1, -h, c.tip_speed, c.stroke_duration, "", 0});
      out.push_back({"condition_" + k + "_up", 1, -h, c.tip_speed, c.stroke_duration, "", 0});
    }
    const double d = v == c.tip_speed ? c.stroke_duration : c.stroke_duration * c.tip_speed / v;
    out.push_back({"test_" + k + "_down", -1, h, v, d, t == n ? "BFE" : "", t});
    out.push_back({"test_" + k + "_up", 1, -h, v, d, t == n || t == n - 1 ? "SE" : "", t});
  };
  for (int t = 1; t <= n; ++t) test(t, c.tip_speed);
  for (std::size_t k = 0; k < c.flow_rate_tip_speeds.size(); ++k)
    test(n + 1 + static_cast<int>(k), c.flow_rate_tip_speeds[k]);
  return out;
}

Ft4Config read_ft4_config(const std::string& path) {
  const toml::table doc = io::parse_toml_file(path);
  return read_ft4_config(doc, path);
}

Ft4Config read_ft4_config(const toml::table& doc, const std::string& path) {
  Ft4Config c;
  c.file = path;
  io::ConfigTable root(doc, path, "");
  c.base_dir = root.get_string("base_dir", "");

  if (auto s = root.optional_table("simulation")) {
    const bool has_dt = s->has("time_step");
    c.time_step = s->get_double("time_step", 0.0);
    if (has_dt) s->require(c.time_step > 0.0, "time_step", "must be > 0 s");
    c.time_step_fraction = s->get_double("time_step_fraction", c.time_step_fraction);
    s->require(!(has_dt && s->has("time_step_fraction")), "time_step",
               "give time_step or time_step_fraction, not both");
    s->require(c.time_step_fraction > 0.0 && c.time_step_fraction <= 1.0, "time_step_fraction",
               "must be in (0, 1]");
    c.gravity = s->get_vec3("gravity", c.gravity);
    dem::read_law_options(*s, c.sim);
    s->finish();
  }

  io::ConfigTable mats = root.table("materials");
  for (const std::string& name : mats.keys()) {
    io::ConfigTable m = mats.table(name);
    c.materials.push_back(dem::read_material(m, name));
  }
  mats.finish();

  for (io::ConfigTable& it : root.tables("interactions")) {
    InteractionEntry e;
    const auto names = it.get_strings("materials");
    it.require(names.size() == 2, "materials", "must name two materials");
    for (const auto& n : names)
      it.require(c.material_index(n) >= 0, "materials", "\"" + n + "\" is not a [materials] entry");
    e.a = names[0];
    e.b = names[1];
    for (const auto& o : c.interactions)
      it.require(!((o.a == e.a && o.b == e.b) || (o.a == e.b && o.b == e.a)), "materials",
                 "this pair already has an interaction");
    e.params = dem::read_interaction_params(it);
    it.finish();
    c.interactions.push_back(e);
  }

  if (auto v = root.optional_table("vessel")) {
    c.vessel_diameter = v->get_double("diameter", c.vessel_diameter);
    v->require(c.vessel_diameter > 0.0, "diameter", "must be > 0 m");
    c.vessel_height = v->get_double("height", c.vessel_height);
    v->require(c.vessel_height > 0.0, "height", "must be > 0 m");
    c.vessel_material = v->get_string("material", c.vessel_material);
    v->finish();
  }
  std::string count_where;  // bed.count or bed.target_height, for the memory check
  {
    io::ConfigTable b = root.table("bed");
    c.bed_material = b.get_string("material", c.bed_material);
    if (b.has("diameter")) {
      b.require(!b.has("diameter_min") && !b.has("diameter_max"), "diameter",
                "give diameter, or diameter_min and diameter_max, not both");
      c.diameter_min = c.diameter_max = b.get_double("diameter");
    } else {
      c.diameter_min = b.get_double("diameter_min");
      c.diameter_max = b.get_double("diameter_max");
    }
    b.require(c.diameter_min > 0.0 && c.diameter_max >= c.diameter_min, "diameter",
              "must be > 0 m (and diameter_min <= diameter_max)");
    const bool has_count = b.has("count"), has_height = b.has("target_height");
    b.require(has_count != has_height || (b.has("load") && !(has_count && has_height)), "count",
              "give count or target_height (one of them)");
    count_where = b.where(has_count ? "count" : "target_height");
    c.count = b.get_int("count", 0);
    if (has_count) b.require(c.count > 0, "count", "must be > 0");
    c.target_height = b.get_double("target_height", 0.0);
    if (has_height) b.require(c.target_height > 0.0, "target_height", "must be > 0 m");
    c.solid_fraction_estimate = b.get_double("solid_fraction_estimate", c.solid_fraction_estimate);
    b.require(c.solid_fraction_estimate > 0.1 && c.solid_fraction_estimate < 0.75,
              "solid_fraction_estimate", "must be in (0.1, 0.75)");
    c.seed = b.get_int("seed", c.seed);
    c.settle_speed = b.get_double("settle_speed", c.settle_speed);
    b.require(c.settle_speed > 0.0, "settle_speed", "must be > 0 m/s");
    c.settle_time_min = b.get_double("settle_time_min", c.settle_time_min);
    c.settle_time_max = b.get_double("settle_time_max", c.settle_time_max);
    b.require(c.settle_time_min >= 0.0 && c.settle_time_max >= c.settle_time_min, "settle_time_max",
              "must be >= settle_time_min >= 0 s");
    c.split_given = b.has("split");
    c.split = b.get_bool("split", c.split);
    c.split_height = b.get_double("split_height", c.split_height);
    b.require(c.split_height > 0.0, "split_height", "must be > 0 m");
    c.bed_save = b.get_string("save", "");
    c.bed_load = b.get_string("load", "");
    c.bed_load_max_overlap = b.get_double("load_max_overlap", c.bed_load_max_overlap);
    b.require(c.bed_load_max_overlap >= 0.0 && c.bed_load_max_overlap < 1.0, "load_max_overlap",
              "must be in [0, 1) (of a sphere's radius)");
    b.require(c.bed_load_max_overlap == 0.05 || !c.bed_load.empty(), "load_max_overlap",
              "applies to a loaded bed only (give bed.load)");
    b.finish();
  }
  if (auto b = root.optional_table("blade")) {
    c.blade_material = b->get_string("material", c.blade_material);
    c.blade_stl = b->get_string("stl", "");
    c.blade_stl_scale = b->get_double("scale", 1.0);
    b->require(c.blade_stl_scale > 0.0, "scale", "must be > 0 (0.001 for an STL in mm)");
    c.blade_stl_translate = b->get_vec3("translate", {});
    c.blade_stl_rotate_axis = b->get_vec3("rotate_axis", {0.0, 0.0, 1.0});
    b->require(norm(c.blade_stl_rotate_axis) > 0.0, "rotate_axis", "must be a non-zero vector");
    c.blade_stl_rotate_angle = b->get_double("rotate_angle", 0.0);
    c.blade_resolution = b->get_choice("resolution", {"coarse", "fine"}, "coarse");
    if (c.blade_resolution == "fine") c.blade = BladeParams::fine();
    c.blade.diameter = b->get_double("diameter", c.blade.diameter);
    b->require(c.blade.diameter > 0.0 && c.blade.diameter < c.vessel_diameter, "diameter",
               "must be > 0 m and smaller than the vessel");
    c.blade.thickness = b->get_double("thickness", c.blade.thickness);
    c.blade.shaft_diameter = b->get_double("shaft_diameter", c.blade.shaft_diameter);
    c.blade_clearance = b->get_double("clearance", c.blade_clearance);
    b->require(c.blade_clearance >= 0.0, "clearance", "must be >= 0 m");
    b->finish();
  }
  {
    double tip = 0.1, helix = 5.0, stroke = 4.5;
    bool conditioning = false;
    std::optional<io::ConfigTable> p = root.optional_table("protocol");
    if (p) {
      c.protocol_method =
          p->get_choice("method",
                        {"stages", "stability_vfr", "compressibility", "shear_cell", "wall_friction"},
                        "stages");
      if (c.protocol_method == "stages") c.protocol_method.clear();
      const bool method = !c.protocol_method.empty();
      const bool vfr = c.protocol_method == "stability_vfr";
      tip = p->get_double("tip_speed", tip);
      p->require(tip > 0.0, "tip_speed", "must be > 0 m/s");
      helix = p->get_double("helix_angle_deg", helix);
      p->require(helix > 0.0 && helix < 90.0, "helix_angle_deg", "must be in (0, 90) deg");
      stroke = p->get_double("stroke_duration", stroke);
      p->require(stroke > 0.0, "stroke_duration", "must be > 0 s");
      conditioning = p->get_bool("conditioning", method);
      c.stability_tests = static_cast<int>(p->get_int("stability_tests", 7));
      p->require(vfr || !p->has("stability_tests"), "stability_tests",
                 "applies to method = \"stability_vfr\" only");
      p->require(c.stability_tests >= 1 && c.stability_tests <= 7, "stability_tests",
                 "must be 1 to 7 (the instrument's 7 repeat tests; fewer for cost)");
      if (p->has("flow_rate_tip_speeds")) {
        p->require(vfr, "flow_rate_tip_speeds", "applies to method = \"stability_vfr\" only");
        c.flow_rate_tip_speeds = p->get_doubles("flow_rate_tip_speeds");
        for (double v : c.flow_rate_tip_speeds)
          p->require(v > 0.0, "flow_rate_tip_speeds", "every tip speed must be > 0 m/s");
        p->require(c.stability_tests + c.flow_rate_tip_speeds.size() <= 99, "flow_rate_tip_speeds",
                   "at most 99 tests in all");
      }
      for (io::ConfigTable& s : p->tables("stages")) {
        p->require(!method, "stages", "method = \"" + c.protocol_method +
                                          "\" generates its stages: give one or the other");
        Stage st;
        st.name = s.get_string("name");
        s.require(is_traverse_phase(st.name), "name",
                  "must not begin with piston_, preshear_ or shear_ (the trace's phases of the "
                  "piston and the shear head)");
        const std::string dir = s.get_choice("direction", {"down", "up"}, "down");
        st.direction = dir == "down" ? -1 : 1;
        st.helix_angle_deg = s.get_double("helix_angle_deg");
        s.require(st.helix_angle_deg != 0.0 && std::fabs(st.helix_angle_deg) < 90.0,
                  "helix_angle_deg", "must be non-zero and within (-90, 90) deg");
        st.tip_speed = s.get_double("tip_speed", tip);
        s.require(st.tip_speed > 0.0, "tip_speed", "must be > 0 m/s");
        st.duration = s.get_double("duration");
        s.require(st.duration > 0.0, "duration", "must be > 0 s");
        st.record = s.get_choice("record", {"", "BFE", "SE"}, "");
        s.finish();
        c.stages.push_back(st);
      }
      p->require(c.stages.empty() || !conditioning || method, "conditioning",
                 "with [[protocol.stages]] list the conditioning strokes as stages");
      p->finish();
    }
    c.tip_speed = tip;
    c.helix_angle_deg = helix;
    c.stroke_duration = stroke;
    c.conditioning = conditioning;
    if (c.protocol_method == "stability_vfr") {
      c.stages = stability_vfr_stages(c);
    } else if (c.protocol_method == "compressibility" || c.shears()) {
      if (conditioning) {
        c.stages.push_back({"conditioning_down", -1, -helix, tip, stroke, "", 0});
        c.stages.push_back({"conditioning_up", 1, -helix, tip, stroke, "", 0});
      }
    } else if (c.stages.empty()) {
      if (conditioning) {
        c.stages.push_back({"conditioning_down", -1, -helix, tip, stroke, "", 0});
        c.stages.push_back({"conditioning_up", 1, -helix, tip, stroke, "", 0});
      }
      c.stages.push_back({"test_down", -1, helix, tip, stroke, "BFE", 0});
      c.stages.push_back({"test_up", 1, -helix, tip, stroke, "SE", 0});
    }
  }
  root.require(c.shears() || !root.has("shear"), "shear",
               "applies to [protocol] method = \"shear_cell\" or \"wall_friction\" only");
  if (auto t = root.optional_table("shear")) {
    ShearParams& q = c.shear;
    q.preshear_stress = t->get_double("preshear_stress", q.preshear_stress);
    t->require(q.preshear_stress > 0.0 && std::isfinite(q.preshear_stress), "preshear_stress",
               "must be > 0 Pa");
    if (t->has("shear_stresses")) q.shear_stresses = t->get_doubles("shear_stresses");
    t->require(!q.shear_stresses.empty(), "shear_stresses", "must list at least one normal stress (Pa)");
    for (std::size_t k = 0; k < q.shear_stresses.size(); ++k)
      t->require(q.shear_stresses[k] > 0.0 && q.shear_stresses[k] < q.preshear_stress &&
                     (k == 0 || q.shear_stresses[k] < q.shear_stresses[k - 1]),
                 "shear_stresses", "must be > 0 Pa, below preshear_stress and decreasing");
    q.head_stl = t->get_string("head_stl", "");
    q.head_stl_scale = t->get_double("head_stl_scale", 1.0);
    t->require(q.head_stl_scale > 0.0, "head_stl_scale", "must be > 0 (0.001 for an STL in mm)");
    q.head_diameter = t->get_double("head_diameter", q.head_diameter);
    t->require(q.head_diameter > 0.0 && q.head_diameter <= c.vessel_diameter, "head_diameter",
               "must be > 0 m and at most the vessel's diameter");
    q.vanes = static_cast<int>(t->get_int("vanes", q.vanes));
    t->require(q.vanes >= 2 && q.vanes <= 72, "vanes", "must be 2 to 72");
    q.vane_height = t->get_double("vane_height", q.vane_height);
    t->require(q.vane_height > 0.0, "vane_height", "must be > 0 m");
    q.vane_thickness = t->get_double("vane_thickness", q.vane_thickness);
    t->require(q.vane_thickness > 0.0 && q.vane_thickness < 0.1 * q.head_diameter, "vane_thickness",
               "must be > 0 m and below a tenth of the head's diameter");
    q.head_material = t->get_string("head_material", "");
    q.clearance = t->get_double("clearance", q.clearance);
    t->require(q.clearance >= 0.0, "clearance", "must be >= 0 m");
    q.spin = t->get_double("spin", q.spin);
    t->require(q.spin > 0.0 && std::isfinite(q.spin), "spin", "must be > 0 rad/s");
    q.max_speed = t->get_double("max_speed", q.max_speed);
    t->require(q.max_speed > 0.0 && std::isfinite(q.max_speed), "max_speed", "must be > 0 m/s");
    q.band = t->get_double("band", q.band);
    t->require(q.band > 0.0 && q.band <= 1.0, "band", "must be in (0, 1] (of the set force)");
    q.window = t->get_double("window", q.window);
    t->require(q.window > 0.0, "window", "must be > 0 s");
    q.load_time = t->get_double("load_time", q.load_time);
    q.load_time_max = t->get_double("load_time_max", q.load_time_max);
    t->require(q.load_time >= q.window && q.load_time_max >= q.load_time, "load_time_max",
               "must be >= load_time >= window > 0 s");
    q.rotation_min = t->get_double("rotation_min", q.rotation_min);
    q.preshear_rotation_min = t->get_double("preshear_rotation_min", q.preshear_rotation_min);
    t->require(q.preshear_rotation_min >= 0.0 && q.rotation_max > q.preshear_rotation_min,
               "preshear_rotation_min", "must be >= 0 rad and below rotation_max");
    q.rotation_max = t->get_double("rotation_max", q.rotation_max);
    t->require(q.rotation_min >= 0.0 && q.rotation_max > q.rotation_min, "rotation_max",
               "must be > rotation_min >= 0 rad");
    q.steady_tolerance = t->get_double("steady_tolerance", q.steady_tolerance);
    t->require(q.steady_tolerance > 0.0 && q.steady_tolerance < 1.0, "steady_tolerance", "must be in (0, 1)");
    q.failure_drop = t->get_double("failure_drop", q.failure_drop);
    t->require(q.failure_drop > 0.0 && q.failure_drop < 1.0, "failure_drop", "must be in (0, 1)");
    q.stress_tolerance = t->get_double("stress_tolerance", q.stress_tolerance);
    t->require(q.stress_tolerance > 0.0 && q.stress_tolerance < 1.0, "stress_tolerance", "must be in (0, 1)");
    t->finish();
  }
  root.require(c.protocol_method == "compressibility" || !root.has("compressibility"),
               "compressibility", "applies to [protocol] method = \"compressibility\" only");
  if (auto t = root.optional_table("compressibility")) {
    CompressionParams& q = c.compression;
    if (t->has("stresses")) q.stresses = t->get_doubles("stresses");
    t->require(!q.stresses.empty(), "stresses", "must list at least one normal stress (Pa)");
    for (std::size_t k = 0; k < q.stresses.size(); ++k)
      t->require(q.stresses[k] > 0.0 && std::isfinite(q.stresses[k]) &&
                     (k == 0 || q.stresses[k] > q.stresses[k - 1]),
                 "stresses", "must be > 0 Pa and increasing");
    q.piston_stl = t->get_string("piston_stl", "");
    q.piston_stl_scale = t->get_double("piston_stl_scale", 1.0);
    t->require(q.piston_stl_scale > 0.0, "piston_stl_scale", "must be > 0 (0.001 for an STL in mm)");
    q.piston_gap = t->get_double("piston_gap", q.piston_gap);
    t->require(q.piston_gap >= 0.0 && q.piston_gap < 0.25 * c.vessel_diameter, "piston_gap",
               "must be >= 0 m and below a quarter of the vessel diameter");
    q.piston_material = t->get_string("piston_material", "");
    q.clearance = t->get_double("clearance", q.clearance);
    t->require(q.clearance >= 0.0, "clearance", "must be >= 0 m");
    q.max_speed = t->get_double("max_speed", q.max_speed);
    t->require(q.max_speed > 0.0 && std::isfinite(q.max_speed), "max_speed", "must be > 0 m/s");
    q.band = t->get_double("band", q.band);
    t->require(q.band > 0.0 && q.band <= 1.0, "band", "must be in (0, 1] (of the set force)");
    q.integral_time = t->get_double("integral_time", q.integral_time);
    t->require(q.integral_time >= 0.0 && std::isfinite(q.integral_time), "integral_time",
               "must be >= 0 s (0 = no integral term)");
    q.hold_time_min = t->get_double("hold_time_min", q.hold_time_min);
    q.hold_time_max = t->get_double("hold_time_max", q.hold_time_max);
    q.window = t->get_double("window", q.window);
    t->require(q.window > 0.0, "window", "must be > 0 s");
    t->require(q.hold_time_min >= q.window && q.hold_time_max >= q.hold_time_min, "hold_time_max",
               "must be >= hold_time_min >= window > 0 s");
    q.creep_rate = t->get_double("creep_rate", q.creep_rate);
    t->require(q.creep_rate > 0.0, "creep_rate", "must be > 0 1/s");
    q.stress_tolerance = t->get_double("stress_tolerance", q.stress_tolerance);
    t->require(q.stress_tolerance > 0.0 && q.stress_tolerance < 1.0, "stress_tolerance",
               "must be in (0, 1) (of the set point)");
    t->finish();
  }
  if (auto o = root.optional_table("output")) {
    c.trace_interval = o->get_double("trace_interval", c.trace_interval);
    o->require(c.trace_interval > 0.0, "trace_interval", "must be > 0 s");
    c.vtk_interval = o->get_double("vtk_interval", c.vtk_interval);
    o->require(c.vtk_interval >= 0.0, "vtk_interval", "must be >= 0 s (0 = none)");
    c.checkpoint_interval = o->get_double("checkpoint_interval", c.checkpoint_interval);
    o->require(c.checkpoint_interval >= 0.0, "checkpoint_interval", "must be >= 0 s (0 = none)");
    o->finish();
  }
  root.finish();
  // A bed that needs more memory than the machine has is refused now, before any allocation.
  if (c.bed_load.empty()) check_particle_memory(particle_estimate(c), count_where);

  // Cross-checks: the named materials exist and every pair that touches has an interaction.
  for (const auto& [key, name] : {std::pair{"bed.material", c.bed_material},
                                  std::pair{"vessel.material", c.vessel_material},
                                  std::pair{"blade.material", c.blade_material}})
    if (c.material_index(name) < 0)
      throw InputError(path + ": " + key + ": \"" + name + "\" is not a [materials] entry");
  auto has_pair = [&](const std::string& a, const std::string& b) {
    for (const auto& e : c.interactions)
      if ((e.a == a && e.b == b) || (e.a == b && e.b == a)) return true;
    return false;
  };
  if (!c.shear.head_material.empty() && c.material_index(c.shear.head_material) < 0)
    throw InputError(path + ": shear.head_material: \"" + c.shear.head_material +
                     "\" is not a [materials] entry");
  if (!c.compression.piston_material.empty() &&
      c.material_index(c.compression.piston_material) < 0)
    throw InputError(path + ": compressibility.piston_material: \"" +
                     c.compression.piston_material + "\" is not a [materials] entry");
  for (const std::string& other : {c.bed_material, c.vessel_material, c.blade_material,
                                   c.piston_material(), c.head_material()})
    if (!has_pair(c.bed_material, other))
      throw InputError(path + ": interactions: no [[interactions]] entry for materials \"" +
                       c.bed_material + "\" and \"" + other + "\"");
  return c;
}

namespace {
std::string num(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  std::string t = s.str();
  if (t.find_first_of(".eEn") == std::string::npos) t += ".0";
  return t;
}
std::string vec(const Vec3& v) {
  std::string s = "[";
  s.append(num(v.x)).append(", ").append(num(v.y)).append(", ").append(num(v.z)).append("]");
  return s;
}
std::string str(const std::string& s) { return "\"" + s + "\""; }
const char* boolean(bool b) { return b ? "true" : "false"; }
}  // namespace

std::string resolved_toml(const Ft4Config& c) {
  std::ostringstream o;
  o << "# ft4dem run configuration, resolved: every default filled in. SI units.\n\n";
  if (!c.base_dir.empty()) o << "base_dir = " << str(c.base_dir) << "  # relative paths start here\n\n";
  o << "[simulation]\n";
  if (c.time_step > 0.0) o << "time_step = " << num(c.time_step) << "  # s\n";
  else o << "time_step_fraction = " << num(c.time_step_fraction) << "  # of the Rayleigh time\n";
  o << "gravity = " << vec(c.gravity) << "  # m/s2\n"
    << "skin = " << num(c.sim.skin) << "  # m, 0 = adaptive (chosen at each neighbour rebuild)\n"
    << "max_overlap_fraction = " << num(c.sim.max_overlap_fraction) << "\n"
    << "clamp_normal_force = " << boolean(c.sim.law.get<dem::NormalHertz>().clamp) << "\n"
    << "cdt_stop_limit = " << boolean(c.sim.law.get<dem::RollingCdt>().stop_limit) << "\n"
    << "tangential_reduce = " << boolean(c.sim.law.get<dem::CohesionSjkr2>().tangential_reduce)
    << "  # cohesion reduces the friction and EPSD caps\n"
    << "rolling_torsion_torque = " << boolean(c.sim.law.get<dem::RollingCdt>().torsion_torque)
    << "  # rolling resistance also resists twist about the normal\n"
    << "wall_lever_arm = "
    << str(c.sim.wall.lever_arm == dem::WallLeverArm::half_overlap ? "half_overlap"
                                                                   : "surface_point")
    << "  # R - overlap/2 (LIGGGHTS) or R - overlap\n"
    << "rolling_reaction_on_walls = " << boolean(c.sim.rolling_reaction_on_walls) << "\n\n";
  for (const auto& m : c.materials)
    o << "[materials." << m.name << "]\nyoungs_modulus = " << num(m.youngs_modulus)
      << "  # Pa\npoisson_ratio = " << num(m.poisson_ratio) << "\ndensity = " << num(m.density)
      << "  # kg/m3\n\n";
  for (const auto& e : c.interactions) {
    const auto& in = e.params;
    o << "[[interactions]]\nmaterials = [" << str(e.a) << ", " << str(e.b) << "]\n"
      << "restitution = " << num(in.restitution) << "\nfriction = " << num(in.friction)
      << "\nrolling_friction = " << num(in.rolling_friction) << "\nrolling_model = "
      << str(in.rolling_model) << "  # one of " << dem::model_name_list<dem::RollingModel>()
      << "\n";
    if (in.rolling_model == "epsd") o << "rolling_damping = " << num(in.rolling_damping) << "\n";
    o << "cohesion_energy_density = " << num(in.cohesion_energy_density) << "  # J/m3\n\n";
  }
  o << "[vessel]\ndiameter = " << num(c.vessel_diameter) << "  # m\nheight = "
    << num(c.vessel_height) << "  # m\nmaterial = " << str(c.vessel_material) << "\n\n";
  o << "[bed]\nmaterial = " << str(c.bed_material) << "\n";
  if (c.diameter_min == c.diameter_max) o << "diameter = " << num(c.diameter_min) << "  # m\n";
  else
    o << "diameter_min = " << num(c.diameter_min) << "  # m\ndiameter_max = "
      << num(c.diameter_max) << "  # m\n";
  if (c.target_height > 0.0)
    o << "target_height = " << num(c.target_height) << "  # m\nsolid_fraction_estimate = "
      << num(c.solid_fraction_estimate) << "\n";
  else if (c.count > 0) o << "count = " << c.count << "\n";
  o << "seed = " << c.seed << "\nsettle_speed = " << num(c.settle_speed)
    << "  # m/s\nsettle_time_min = " << num(c.settle_time_min) << "  # s\nsettle_time_max = "
    << num(c.settle_time_max) << "  # s\nsplit = " << boolean(c.splits())
    << "\nsplit_height = " << num(c.split_height) << "  # m\n";
  if (!c.bed_save.empty()) o << "save = " << str(c.bed_save) << "\n";
  if (!c.bed_load.empty())
    o << "load = " << str(c.bed_load) << "\nload_max_overlap = " << num(c.bed_load_max_overlap)
      << "  # of the radius\n";
  o << "\n[blade]\nmaterial = " << str(c.blade_material) << "\n";
  if (!c.blade_stl.empty())
    o << "stl = " << str(c.blade_stl) << "\nscale = " << num(c.blade_stl_scale)
      << "\ntranslate = " << vec(c.blade_stl_translate) << "  # m\nrotate_axis = "
      << vec(c.blade_stl_rotate_axis) << "\nrotate_angle = " << num(c.blade_stl_rotate_angle)
      << "  # rad\n";
  else o << "resolution = " << str(c.blade_resolution) << "\n";
  o << "diameter = " << num(c.blade.diameter) << "  # m\nthickness = " << num(c.blade.thickness)
    << "  # m\nshaft_diameter = " << num(c.blade.shaft_diameter) << "  # m\nclearance = "
    << num(c.blade_clearance) << "  # m\n\n";
  o << "[protocol]\n";
  if (!c.protocol_method.empty()) {
    // The method's parameters; its stages follow from them (stability_vfr_stages).
    o << "method = " << str(c.protocol_method) << "\ntip_speed = " << num(c.tip_speed)
      << "  # m/s\nhelix_angle_deg = " << num(c.helix_angle_deg)
      << "  # deg\nstroke_duration = " << num(c.stroke_duration)
      << "  # s at tip_speed\nconditioning = " << boolean(c.conditioning) << "\n";
    if (c.protocol_method == "stability_vfr") {
      o << "stability_tests = " << c.stability_tests << "\nflow_rate_tip_speeds = [";
      for (std::size_t k = 0; k < c.flow_rate_tip_speeds.size(); ++k)
        o << (k ? ", " : "") << num(c.flow_rate_tip_speeds[k]);
      o << "]  # m/s\n";
    }
    if (c.shears()) {
      const ShearParams& q = c.shear;
      o << "\n[shear]\npreshear_stress = " << num(q.preshear_stress) << "  # Pa\nshear_stresses = [";
      for (std::size_t k = 0; k < q.shear_stresses.size(); ++k)
        o << (k ? ", " : "") << num(q.shear_stresses[k]);
      o << "]  # Pa\n";
      if (!q.head_stl.empty())
        o << "head_stl = " << str(q.head_stl) << "\nhead_stl_scale = " << num(q.head_stl_scale) << "\n";
      o << "head_diameter = " << num(q.head_diameter) << "  # m\nvanes = " << q.vanes
        << "\nvane_height = " << num(q.vane_height) << "  # m\nvane_thickness = "
        << num(q.vane_thickness) << "  # m\n";
      if (!q.head_material.empty()) o << "head_material = " << str(q.head_material) << "\n";
      o << "clearance = " << num(q.clearance) << "  # m\nspin = " << num(q.spin)
        << "  # rad/s\nmax_speed = " << num(q.max_speed) << "  # m/s\nband = " << num(q.band)
        << "\nload_time = " << num(q.load_time) << "  # s\nload_time_max = " << num(q.load_time_max)
        << "  # s\npreshear_rotation_min = " << num(q.preshear_rotation_min)
        << "  # rad\nrotation_min = " << num(q.rotation_min) << "  # rad\nrotation_max = "
        << num(q.rotation_max) << "  # rad\nwindow = " << num(q.window)
        << "  # s\nsteady_tolerance = " << num(q.steady_tolerance) << "\nfailure_drop = "
        << num(q.failure_drop) << "\nstress_tolerance = " << num(q.stress_tolerance) << "\n";
    }
    if (c.protocol_method == "compressibility") {
      const CompressionParams& q = c.compression;
      o << "\n[compressibility]\nstresses = [";
      for (std::size_t k = 0; k < q.stresses.size(); ++k) o << (k ? ", " : "") << num(q.stresses[k]);
      o << "]  # Pa\n";
      if (!q.piston_stl.empty())
        o << "piston_stl = " << str(q.piston_stl) << "\npiston_stl_scale = " << num(q.piston_stl_scale) << "\n";
      o << "piston_gap = " << num(q.piston_gap) << "  # m\n";
      if (!q.piston_material.empty()) o << "piston_material = " << str(q.piston_material) << "\n";
      o << "clearance = " << num(q.clearance) << "  # m\nmax_speed = " << num(q.max_speed)
        << "  # m/s\nband = " << num(q.band) << "  # of the set force\nintegral_time = "
        << num(q.integral_time) << "  # s\nhold_time_min = "
        << num(q.hold_time_min) << "  # s\nhold_time_max = " << num(q.hold_time_max)
        << "  # s\nwindow = " << num(q.window) << "  # s\ncreep_rate = "
        << num(q.creep_rate) << "  # 1/s\nstress_tolerance = " << num(q.stress_tolerance) << "\n";
    }
  } else {
    for (const auto& s : c.stages)
      o << "[[protocol.stages]]\nname = " << str(s.name) << "\ndirection = "
        << str(s.direction < 0 ? "down" : "up") << "\nhelix_angle_deg = "
        << num(s.helix_angle_deg) << "  # > 0 anticlockwise seen from above\ntip_speed = "
        << num(s.tip_speed) << "  # m/s\nduration = " << num(s.duration)
        << "  # s\nrecord = " << str(s.record) << "\n";
  }
  o << "\n[output]\ntrace_interval = " << num(c.trace_interval) << "  # s\nvtk_interval = "
    << num(c.vtk_interval) << "  # s\ncheckpoint_interval = " << num(c.checkpoint_interval)
    << "  # s of wall time\n";
  return o.str();
}

}  // namespace ft4dem::ft4

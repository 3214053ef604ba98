#include "ft4/summary.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

#include "core/version.hpp"
#include "ft4/indices.hpp"
#include "ft4/shear.hpp"

namespace ft4dem::ft4 {

using json = nlohmann::json;

RunSummary summarize(const std::vector<StepRecord>& records) {
  RunSummary out;
  double se_sum = 0.0;
  int se_n = 0;
  for (const StepRecord& r : records) {
    if (r.kind == "settle") out.settled = r.converged;
    if (r.kind == "piston") out.pistons.push_back(r);
    if (r.kind == "shear") out.shears.push_back(r);
    if (r.kind != "blade_traverse") continue;
    out.stages.push_back({r.name, r.record, r.energy, r.work_check, r.distance, r.energy_torque});
    if (r.record == "BFE") out.bfe = r.energy;
    if (r.record == "SE") {
      se_sum = se_n ? se_sum + r.energy : r.energy;
      ++se_n;
    }
  }
  if (se_n) out.se = se_sum / se_n;
  return out;
}

std::string summary_json(const Ft4Config& c, const std::string& hash, const RunSummary& out) {
  const double rv = 0.5 * c.vessel_diameter;
  json j;
  j["status"] = "ok";
  j["ft4dem_version"] = VERSION;
  j["config"] = c.file;
  j["config_hash"] = hash;
  j["units"] = {{"BFE_J", "J"}, {"SE_J", "J"}, {"BFE_mJ_per_g", "mJ/g"}, {"bed_mass_kg", "kg"},
                {"bed_height_m", "m"}, {"bulk_density_kg_per_m3", "kg/m3"}, {"time_step_s", "s"},
                {"wall_time_s", "s"}, {"stages.energy_J", "J"}, {"stages.energy_torque_J", "J"},
                {"stages.distance_m", "m"}};
  j["BFE_J"] = out.bfe;
  j["SE_J"] = out.se;
  const double grams = out.bed_mass * 1000.0;
  j["BFE_mJ_per_g"] = grams > 0 ? out.bfe * 1000.0 / grams : 0.0;
  j["SE_mJ_per_g"] = grams > 0 ? out.se * 1000.0 / grams : 0.0;
  j["bed_mass_kg"] = out.bed_mass;
  j["bed_height_m"] = out.bed_height;
  j["bulk_density_kg_per_m3"] = out.bed_mass / (M_PI * rv * rv * out.bed_height);
  j["particles_inserted"] = out.particles_inserted;
  j["particles"] = out.particles;
  j["settled"] = out.settled;
  j["time_step_s"] = out.time_step;
  j["steps"] = out.steps;
  j["wall_time_s"] = out.wall_time;
  j["threads"] = out.threads;
  j["blade_triangles"] = out.blade_triangles;
  j["stages"] = json::array();
  for (std::size_t k = 0; k < out.stages.size(); ++k) {
    const auto& s = out.stages[k];
    json e = {{"name", s.name}, {"record", s.record}, {"energy_J", s.energy},
              {"energy_torque_J", s.energy_torque},
              {"work_check_J", s.work_check}, {"distance_m", s.distance}};
    if (k < c.stages.size() && c.stages[k].test > 0) e["test"] = c.stages[k].test;
    j["stages"].push_back(e);
  }
  if (c.protocol_method == "stability_vfr") {
    const ProgrammeIndices ix =
        stability_vfr_indices(c, out.stages, out.bed_mass, M_PI * rv * rv * out.bed_height);
    json p;
    p["method"] = c.protocol_method;
    p["units"] = {{"BFE_J", "J"}, {"SE_J", "J"}, {"SE_mJ_per_g", "mJ/g"}, {"SI", "1"},
                  {"FRI", "1"}, {"CBD_kg_per_m3", "kg/m3"}, {"tests.tip_speed_m_per_s", "m/s"},
                  {"tests.down_J", "J"}, {"tests.up_J", "J"}, {"simulated_time_s", "s"}};
    p["definitions"] = {
        {"BFE_J", "E7: the down-traverse energy of test 7"},
        {"SI", "E7 / E1"},
        {"FRI", "E(10 mm/s) / E(100 mm/s) of the flow rate series (E11 / E8 in the full method)"},
        {"SE_J", "(U6 + U7) / 2: the mean up-traverse energy of tests 6 and 7"},
        {"SE_mJ_per_g", "SE_J per split mass"},
        {"CBD_kg_per_m3", "split mass / split volume (bulk_density_kg_per_m3); ft4dem splits the "
                          "settled bed before the first conditioning"}};
    if (ix.bfe) p["BFE_J"] = *ix.bfe;
    if (ix.si) p["SI"] = *ix.si;
    if (ix.fri) p["FRI"] = *ix.fri;
    if (ix.se) p["SE_J"] = *ix.se;
    if (ix.se_per_mass) p["SE_mJ_per_g"] = *ix.se_per_mass;
    p["CBD_kg_per_m3"] = ix.cbd;
    p["not_formed"] = ix.not_formed;
    p["tests"] = json::array();
    for (const TestEnergy& t : ix.tests)
      p["tests"].push_back({{"test", t.test}, {"series", t.series},
                            {"tip_speed_m_per_s", t.tip_speed}, {"down_J", t.down},
                            {"up_J", t.up}, {"down_stage", t.down_stage},
                            {"up_stage", t.up_stage}});
    double sim_time = 0.0;
    for (const Stage& s : c.stages) sim_time += s.duration;
    p["simulated_time_s"] = sim_time;
    j["programme"] = p;
  }
  if (c.protocol_method == "compressibility") {
    const CompressionParams& q = c.compression;
    json p;
    p["method"] = c.protocol_method;
    p["units"] = {{"reference_height_m", "m"}, {"points.set_stress_Pa", "Pa"},
                  {"points.normal_stress_Pa", "Pa"}, {"points.peak_stress_Pa", "Pa"},
                  {"points.overshoot_percent", "%"}, {"points.height_m", "m"},
                  {"points.compressibility_percent", "%"},
                  {"points.compressibility_from_surface_percent", "%"}, {"surface_height_m", "m"},
                  {"points.hold_time_s", "s"}, {"points.creep_rate_per_s", "1/s"}, {"creep_rate_per_s", "1/s"},
                  {"points.work_J", "J"}, {"points.mean_overlap_m", "m"},
                  {"points.mean_overlap_per_diameter", "1"}, {"area_m2", "m2"}};
    p["definitions"] = {
        {"normal_stress_Pa", "the piston's axial force over the vessel's cross-section, mean "
                             "over the last window of the hold"},
        {"compressibility_percent", "100 (h0 - h) / h0: h0 the bed's height before the piston "
                                    "(the split height), h the piston face's mean height over "
                                    "the last window"},
        {"surface_height_m", "the piston face's height where the 1 ms mean stress first reached "
                             "10% of the first set point: the bed's surface as the piston finds "
                             "it (with coarse spheres, spheres whose centres lie below the split "
                             "stand up to a radius above it)"},
        {"compressibility_from_surface_percent", "100 (hs - h) / hs, hs = surface_height_m"},
        {"overshoot_percent", "100 (peak stress in the step / set point - 1), >= 0"},
        {"converged", "the bed stopped creeping (its strain rate, the piston's speed over the "
                      "window / h0, below creep_rate, and the window's mean stress within "
                      "stress_tolerance of the set point) between hold_time_min and "
                      "hold_time_max"},
        {"creep_rate_per_s", "the bed's strain rate over the last window"},
        {"mean_overlap_m", "mean overlap of the particle-particle contacts at the end of the "
                           "hold (the part of the compression that is contact deformation "
                           "grows with it; docs/ft4.md)"}};
    p["area_m2"] = M_PI * rv * rv;
    p["reference_height_m"] = out.pistons.empty() ? 0.0 : out.pistons[0].piston.reference_height;
    const double hs = out.pistons.empty() ? 0.0 : out.pistons[0].piston.surface_height;
    p["surface_height_m"] = hs;
    p["window_s"] = q.window;
    p["creep_rate_per_s"] = q.creep_rate;
    p["stress_tolerance"] = q.stress_tolerance;
    p["points"] = json::array();
    bool all = true;
    for (const StepRecord& r : out.pistons) {
      const PistonRecord& x = r.piston;
      const double h0 = x.reference_height;
      all = all && r.converged;
      p["points"].push_back(
          {{"name", r.name}, {"set_stress_Pa", x.set_stress}, {"normal_stress_Pa", x.stress},
           {"peak_stress_Pa", x.peak_stress},
           {"overshoot_percent", std::max(0.0, 100.0 * (x.peak_stress / x.set_stress - 1.0))},
           {"height_m", x.height},
           {"compressibility_percent", h0 > 0 ? 100.0 * (h0 - x.height) / h0 : 0.0},
           {"compressibility_from_surface_percent", hs > 0 ? 100.0 * (hs - x.height) / hs : 0.0},
           {"hold_time_s", x.hold_time}, {"converged", r.converged},
           {"creep_rate_per_s", x.creep_rate}, {"work_J", r.energy},
           {"mean_overlap_m", x.mean_overlap},
           {"mean_overlap_per_diameter", x.mean_overlap / c.diameter_max},
           {"contacts", x.contacts}});
    }
    p["converged"] = all;
    j["compressibility"] = p;
  }
  if (c.shears()) {
    const ShearParams& q = c.shear;
    json p;
    p["method"] = c.protocol_method;
    p["units"] = {{"points.set_stress_Pa", "Pa"}, {"points.normal_stress_Pa", "Pa"},
                  {"points.shear_stress_Pa", "Pa"}, {"points.peak_shear_stress_Pa", "Pa"},
                  {"points.rotation_rad", "rad"}, {"points.height_m", "m"},
                  {"head_radius_m", "m"}, {"spin_rad_per_s", "rad/s"}, {"tip_speed_m_per_s", "m/s"},
                  {"inertial_number", "1"}};
    const double r = 0.5 * q.head_diameter;
    p["head_radius_m"] = r;
    p["head"] = q.head_stl.empty() ? (c.protocol_method == "shear_cell" ? "vaned" : "disc") : q.head_stl;
    p["spin_rad_per_s"] = q.spin;
    p["tip_speed_m_per_s"] = q.spin * r;
    p["points"] = json::array();
    double rho = 0.0;
    for (const auto& m : c.materials)
      if (m.name == c.bed_material) rho = m.density;
    for (const StepRecord& s : out.shears) {
      const ShearRecord& x = s.shear;
      json e = {{"name", s.name}, {"kind", x.kind}, {"set_stress_Pa", x.set_stress},
                {"normal_stress_Pa", x.sigma}, {"shear_stress_Pa", x.tau},
                {"peak_shear_stress_Pa", x.peak_tau}, {"rotation_rad", x.rotation},
                {"height_m", x.height}, {"steady", x.steady}, {"failed", x.failed},
                {"converged", s.converged}};
      if (c.protocol_method == "wall_friction" && x.sigma > 0)
        e["wall_friction_angle_deg"] = std::atan(x.tau / x.sigma) * 180.0 / M_PI;
      // Inertial number of the sheared layer (taken as 5 diameters thick): I = gamma_dot d /
      // sqrt(sigma / rho_p); quasi-static below ~1e-3.
      if (x.sigma > 0 && rho > 0)
        e["inertial_number"] = q.spin * r / (5.0 * c.diameter_max) * c.diameter_max /
                               std::sqrt(x.sigma / rho);
      p["points"].push_back(e);
    }
    p["definitions"] = {
        {"shear_stress_Pa", "tau = 3 T / (2 pi R^3) from the torque T resisting the head's turn "
                            "(a uniform stress over a disc of radius R): the steady value (mean of "
                            "the last window) for a pre-shear or a wall-friction point, the peak "
                            "(largest window mean: the failure stress) for a shear point"},
        {"normal_stress_Pa", "the head's axial force / (pi R^2), mean over the last window"},
        {"inertial_number", "(spin R / 5 d) d / sqrt(normal stress / particle density): the "
                            "sheared layer taken as 5 diameters"}};
    if (c.protocol_method == "shear_cell") {
      const YieldLocus y = yield_locus(out.shears);
      json l = {{"points", y.points}, {"cohesion_Pa", y.cohesion},
                {"cohesion_ci95_Pa", y.cohesion_ci95}, {"slope", y.slope},
                {"angle_of_internal_friction_deg", y.phi_deg}, {"r2", y.r2},
                {"preshear_normal_stress_Pa", y.preshear_sigma},
                {"preshear_shear_stress_Pa", y.preshear_tau},
                {"unconfined_yield_strength_Pa", y.uys}, {"major_principal_stress_Pa", y.mps},
                {"mps_from_tangent_at_preshear", y.mps_through_tangent}};
      l["FFC"] = y.ffc ? json(*y.ffc) : json(nullptr);
      l["definitions"] = {
          {"cohesion_Pa", "the intercept of the yield locus tau = c + sigma tan(phi), a least-"
                          "squares line through the shear points' failure stresses; "
                          "cohesion_ci95_Pa the half-width of its 95% interval (t, n - 2 dof)"},
          {"unconfined_yield_strength_Pa", "sigma_c: the Mohr circle through the origin tangent "
                                           "to the locus, 2 c (1 + sin phi) / cos phi"},
          {"major_principal_stress_Pa", "sigma_1: the larger end of the Mohr circle through the "
                                        "mean pre-shear point tangent to the locus (when the "
                                        "pre-shear point lies above the fitted locus: the circle "
                                        "tangent at it to a line of the locus's slope, and "
                                        "mps_from_tangent_at_preshear is true)"},
          {"FFC", "sigma_1 / sigma_c (null when sigma_c <= 0: free flowing)"}};
      p["yield_locus"] = l;
      p["units"]["yield_locus.cohesion_Pa"] = "Pa";
      p["units"]["yield_locus.unconfined_yield_strength_Pa"] = "Pa";
      p["units"]["yield_locus.major_principal_stress_Pa"] = "Pa";
      p["units"]["yield_locus.angle_of_internal_friction_deg"] = "deg";
      j["shear_cell"] = p;
    } else {
      // The wall yield locus: tau = c_w + sigma tan(phi_w) through the lower-stress points.
      std::vector<StepRecord> pts;
      for (std::size_t k = 1; k < out.shears.size(); ++k) {
        StepRecord s = out.shears[k];
        s.shear.kind = "shear";
        pts.push_back(s);
      }
      const YieldLocus y = yield_locus(pts);
      p["wall_yield_locus"] = {{"points", y.points}, {"adhesion_Pa", y.cohesion},
                               {"adhesion_ci95_Pa", y.cohesion_ci95}, {"slope", y.slope},
                               {"wall_friction_angle_deg", y.phi_deg}, {"r2", y.r2}};
      p["units"]["wall_yield_locus.adhesion_Pa"] = "Pa";
      p["units"]["wall_yield_locus.wall_friction_angle_deg"] = "deg";
      p["units"]["points.wall_friction_angle_deg"] = "deg";
      j["wall_friction"] = p;
    }
  }
  return j.dump(2) + "\n";
}

}  // namespace ft4dem::ft4

#include "ft4/summary.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

#include "core/version.hpp"
#include "ft4/indices.hpp"

namespace ft4dem::ft4 {

using json = nlohmann::json;

RunSummary summarize(const std::vector<StepRecord>& records) {
  RunSummary out;
  double se_sum = 0.0;
  int se_n = 0;
  for (const StepRecord& r : records) {
    if (r.kind == "settle") out.settled = r.converged;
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
  return j.dump(2) + "\n";
}

}  // namespace ft4dem::ft4

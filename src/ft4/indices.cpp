#include "ft4/indices.hpp"

#include <cmath>

#include "core/error.hpp"

namespace ft4dem::ft4 {

namespace {
bool same_speed(double a, double b) { return std::fabs(a - b) <= 1e-9 * std::fabs(b); }
}  // namespace

ProgrammeIndices stability_vfr_indices(const Ft4Config& c, const std::vector<StageResult>& stages,
                                       double bed_mass, double bed_volume) {
  if (stages.size() != c.stages.size())
    throw SimulationError("stability_vfr_indices: " + std::to_string(stages.size()) +
                          " stage results for " + std::to_string(c.stages.size()) + " stages");
  ProgrammeIndices out;
  const int n = c.stability_tests;
  const int total = n + static_cast<int>(c.flow_rate_tip_speeds.size());
  out.tests.resize(total);
  for (int t = 0; t < total; ++t) {
    out.tests[t].test = t + 1;
    out.tests[t].series = t < n ? "stability" : "flow_rate";
  }
  for (std::size_t k = 0; k < stages.size(); ++k) {
    const Stage& s = c.stages[k];
    if (s.test < 1 || s.test > total) continue;  // conditioning
    TestEnergy& e = out.tests[s.test - 1];
    e.tip_speed = s.tip_speed;
    if (s.direction < 0) {
      e.down = stages[k].energy;
      e.down_stage = s.name;
    } else {
      e.up = stages[k].energy;
      e.up_stage = s.name;
    }
  }
  auto down = [&](int t) { return out.tests[t - 1].down; };
  auto up = [&](int t) { return out.tests[t - 1].up; };
  const std::string shortened =
      "; this programme has " + std::to_string(n) + " stability test" + (n == 1 ? "" : "s") +
      " ([protocol] stability_tests = " + std::to_string(n) + ")";
  if (n == 7) {
    out.bfe = down(7);
    if (down(1) != 0.0) out.si = down(7) / down(1);
    else out.not_formed["SI"] = "E1 = 0 (the blade did no work in test 1)";
    out.se = 0.5 * (up(6) + up(7));
    if (bed_mass > 0.0) out.se_per_mass = *out.se * 1000.0 / (bed_mass * 1000.0);
  } else {
    out.not_formed["BFE"] = "BFE is E7, the energy of test 7" + shortened +
                            "; the top-level BFE_J is the energy of test " + std::to_string(n);
    out.not_formed["SI"] = "SI = E7 / E1 needs tests 1 and 7" + shortened;
    out.not_formed["SE"] = "SE is the mean up energy of tests 6 and 7 per split mass" + shortened +
                           "; the top-level SE_J is that of test" +
                           (n > 1 ? "s " + std::to_string(n - 1) + " and " : " ") +
                           std::to_string(n);
  }
  const auto& v = c.flow_rate_tip_speeds;
  if (v.size() >= 2 && same_speed(v.front(), 0.1) && same_speed(v.back(), 0.01)) {
    const double e100 = down(n + 1), e10 = down(total);
    if (e100 != 0.0) out.fri = e10 / e100;
    else out.not_formed["FRI"] = "the energy at 100 mm/s is 0 (the blade did no work)";
  } else {
    out.not_formed["FRI"] =
        "FRI = E(10 mm/s) / E(100 mm/s) needs a flow rate series that begins at 0.1 m/s and "
        "ends at 0.01 m/s ([protocol] flow_rate_tip_speeds, default [0.1, 0.07, 0.04, 0.01])";
  }
  out.cbd = bed_volume > 0.0 ? bed_mass / bed_volume : 0.0;
  return out;
}

std::map<std::string, std::string> indices_not_formed(const Ft4Config& c) {
  if (c.protocol_method != "stability_vfr") {
    const std::string method = c.protocol_method.empty() ? "stages" : c.protocol_method;
    const std::string why = "the configuration runs no stability and variable flow rate "
                            "programme ([protocol] method = \"" + method +
                            "\"; set method = \"stability_vfr\", as examples/ft4_stability_vfr.toml)";
    return {{"BFE", why}, {"SI", why}, {"FRI", why}, {"SE", why}, {"CBD", why}};
  }
  // Every traverse with a nonzero energy: what is left unformed is the programme's shape.
  std::vector<StageResult> stages(c.stages.size());
  for (StageResult& s : stages) s.energy = 1.0;
  return stability_vfr_indices(c, stages, 1.0, 1.0).not_formed;
}

}  // namespace ft4dem::ft4

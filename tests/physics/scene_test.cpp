// The scene command's library side on the example scenes in examples/scenes/.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "dem/scene.hpp"
#include "physics_util.hpp"
#include "../common/tmp_dir.hpp"

namespace ft4dem::physics_test {
namespace {

std::string example(const std::string& name) {
  return std::string(FT4DEM_SOURCE_DIR) + "/examples/scenes/" + name;
}

// Every example scene loads (keys, materials, fills, STL) without error.
TEST(PhysicsScene, ExamplesLoad) {
  for (const char* name : {"normal_impact.toml", "oblique_impact.toml", "sliding_rolling.toml",
                           "box_fill.toml", "mesh_wall.toml"}) {
    dem::SceneRun run;
    EXPECT_NO_THROW({
      Simulation sim = dem::load_scene(example(name), run, 1);
      sim.prepare();
    }) << name;
  }
}

// normal_impact.toml through load_scene + run_scene: the last row of particles.csv has the
// rebound speed e v0 = 0.8 m/s within 1%, and contacts.csv / bodies.csv are written.
TEST(PhysicsScene, NormalImpactExampleReboundsAtRestitution) {
  dem::SceneRun run;
  Simulation sim = dem::load_scene(example("normal_impact.toml"), run, 1);
  const std::string out = ft4test::tmp_dir() + "/scene_normal_impact";
  dem::run_scene(sim, run, out, false);
  std::ifstream f(out + "/particles.csv");
  std::string line, last;
  int rows = 0;
  while (std::getline(f, line))
    if (!line.empty() && line[0] != '#' && line[0] != 't') {
      last = line;
      ++rows;
    }
  EXPECT_EQ(rows, 21);  // t = 0 and every 1e-5 s to 2e-4 s
  std::vector<double> col;
  std::stringstream ss(last);
  for (std::string c; std::getline(ss, c, ',');) col.push_back(std::stod(c));
  ASSERT_EQ(col.size(), 11u);
  EXPECT_NEAR(col[7], 0.8, 0.008);  // vz
  EXPECT_TRUE(std::filesystem::exists(out + "/contacts.csv"));
  EXPECT_TRUE(std::filesystem::exists(out + "/bodies.csv"));
  std::printf("[measured] scene normal impact: vz' %.6g (e v0 = 0.8)\n", col[7]);
}

}  // namespace
}  // namespace ft4dem::physics_test

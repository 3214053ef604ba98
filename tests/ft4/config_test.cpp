#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.hpp"
#include "ft4/config.hpp"
#include "tiny_config.hpp"
#include "../common/tmp_dir.hpp"

using ft4dem::InputError;
using ft4dem::ft4::read_ft4_config;

namespace {
const std::string TMP = ft4test::tmp_dir();

std::string error_of(const std::string& text) {
  const std::string path = ft4test::write_text(TMP + "/bad.toml", text);
  try {
    read_ft4_config(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Ft4Config, DefaultExampleHasThePapersProtocol) {
  const auto c = read_ft4_config(std::string(FT4DEM_SOURCE_DIR) + "/examples/ft4_default.toml");
  ASSERT_EQ(c.stages.size(), 2u);
  EXPECT_EQ(c.stages[0].record, "BFE");
  EXPECT_EQ(c.stages[0].direction, -1);
  EXPECT_DOUBLE_EQ(c.stages[0].helix_angle_deg, 5.0);
  EXPECT_EQ(c.stages[1].record, "SE");
  EXPECT_EQ(c.stages[1].direction, 1);
  EXPECT_DOUBLE_EQ(c.stages[1].helix_angle_deg, -5.0);
  EXPECT_DOUBLE_EQ(c.stages[0].duration, 4.5);
  EXPECT_EQ(c.count, 1700);
  EXPECT_DOUBLE_EQ(c.diameter_min, 0.004);
  EXPECT_DOUBLE_EQ(c.vessel_diameter, 0.05);
  EXPECT_DOUBLE_EQ(c.vessel_height, 0.09);
  EXPECT_DOUBLE_EQ(c.split_height, 0.05);
}

TEST(Ft4Config, ResolvedConfigurationReadsBackToItself) {
  const std::string path = ft4test::write_text(TMP + "/tiny.toml", ft4test::tiny_config());
  const auto c = read_ft4_config(path);
  const std::string resolved = ft4dem::ft4::resolved_toml(c);
  const std::string again_path = ft4test::write_text(TMP + "/resolved.toml", resolved);
  const auto c2 = read_ft4_config(again_path);
  EXPECT_EQ(ft4dem::ft4::resolved_toml(c2), resolved);
}

TEST(Ft4Config, ConditioningAddsTwoClockwiseStrokesBeforeTheTest) {
  std::string text = ft4test::tiny_config();
  text.replace(text.find("[protocol]\n"), 11, "[protocol]\nconditioning = true\n");
  const auto c = read_ft4_config(ft4test::write_text(TMP + "/cond.toml", text));
  ASSERT_EQ(c.stages.size(), 4u);
  EXPECT_EQ(c.stages[0].name, "conditioning_down");
  EXPECT_LT(c.stages[0].helix_angle_deg, 0.0);
  EXPECT_EQ(c.stages[0].direction, -1);
  EXPECT_EQ(c.stages[2].record, "BFE");
}

TEST(Ft4Config, BadInputNamesFileLineAndKey) {
  const std::string good = ft4test::tiny_config();
  auto with = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    t.replace(at, from.size(), to);
    return t;
  };
  std::string msg = error_of(with("count = 420", "count = 420\ncolour = 3"));
  EXPECT_NE(msg.find("bad.toml:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("bed.colour"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown key"), std::string::npos) << msg;

  msg = error_of(with("restitution = 0.45", "restitution = 1.5"));
  EXPECT_NE(msg.find("interactions[0].restitution"), std::string::npos) << msg;
  EXPECT_NE(msg.find("(0, 1]"), std::string::npos) << msg;

  msg = error_of(with("friction = 0.5", "friction = -0.1"));
  EXPECT_NE(msg.find("interactions[0].friction"), std::string::npos) << msg;

  msg = error_of(with("count = 420", "count = 420\ntarget_height = 0.05"));
  EXPECT_NE(msg.find("count or target_height"), std::string::npos) << msg;

  msg = error_of(with("[[interactions]]\nmaterials = [\"particle\", \"blade\"]",
                      "[[interactions]]\nmaterials = [\"blade\", \"vessel\"]"));
  EXPECT_NE(msg.find("no [[interactions]] entry for materials \"particle\" and \"blade\""),
            std::string::npos)
      << msg;

  msg = error_of(with("diameter = 0.005", "diameter = \"big\""));
  EXPECT_NE(msg.find("bed.diameter"), std::string::npos) << msg;
  EXPECT_NE(msg.find("expected a number"), std::string::npos) << msg;
}

// What a measurement's key reads from a run's summary.json: a top-level number, a dotted key
// into the FT4 programme's object, and why there is none (the programme's own reason where it
// could not form the index).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "calibrate/input.hpp"
#include "ft4/config.hpp"
#include "ft4/indices.hpp"

using ft4dem::calibrate::summary_field;
using ft4dem::calibrate::summary_value;
using nlohmann::json;

TEST(CalibrateMeasurements, KeysReadTopLevelAndNestedNumbers) {
  const json s = json::parse(R"({"BFE_mJ_per_g": 0.37, "bulk_density_kg_per_m3": 1185.0,
      "programme": {"SI": 0.93, "FRI": 0.64, "CBD_kg_per_m3": 1185.0,
                    "not_formed": {}}})");
  std::string why;
  EXPECT_EQ(summary_value(s, "BFE_mJ_per_g", why), 0.37);
  EXPECT_EQ(summary_value(s, "programme.SI", why), 0.93);
  EXPECT_EQ(summary_value(s, "programme.FRI", why), 0.64);
  EXPECT_EQ(summary_value(s, "programme.CBD_kg_per_m3", why), 1185.0);
  // Every programme key is a field of one of the programme's indices, in its unit.
  for (const char* k : {"programme.SI", "programme.FRI", "programme.BFE_J", "programme.SE_J",
                        "programme.SE_mJ_per_g", "programme.CBD_kg_per_m3"}) {
    ASSERT_NE(summary_field(k), nullptr) << k;
    EXPECT_STRNE(summary_field(k)->programme_index, "") << k;
  }
  EXPECT_STREQ(summary_field("programme.SI")->unit, "1");
  EXPECT_STREQ(summary_field("programme.CBD_kg_per_m3")->quantity,
               summary_field("bulk_density_kg_per_m3")->quantity);  // one measurement, refused twice
  EXPECT_STREQ(summary_field("BFE_J")->programme_index, "");
  EXPECT_EQ(summary_field("programme.E7"), nullptr);
}

TEST(CalibrateMeasurements, AMissingNumberSaysWhy) {
  std::string why;
  const json single = json::parse(R"({"BFE_mJ_per_g": 0.37})");
  EXPECT_FALSE(summary_value(single, "SE_mJ_per_g", why));
  EXPECT_EQ(why, "has no number \"SE_mJ_per_g\"");
  EXPECT_FALSE(summary_value(single, "programme.SI", why));
  EXPECT_NE(why.find("has no \"programme\" object"), std::string::npos) << why;
  const json shortened = json::parse(R"({"programme": {"FRI": 0.64,
      "not_formed": {"SI": "SI = E7 / E1 needs tests 1 and 7; this programme has 2 stability tests"}}})");
  EXPECT_FALSE(summary_value(shortened, "programme.SI", why));
  EXPECT_NE(why.find("the programme did not form SI: SI = E7 / E1 needs tests 1 and 7"),
            std::string::npos) << why;
  const json text = json::parse(R"({"programme": {"SI": "0.9"}})");
  EXPECT_FALSE(summary_value(text, "programme.SI", why));
  EXPECT_EQ(why, "has no number \"programme.SI\"");
}

TEST(CalibrateMeasurements, TheProgrammeExampleMeasuresFiveNumbersItsBaseForms) {
  const auto in = ft4dem::calibrate::read_calibration(
      std::string(FT4DEM_SOURCE_DIR) + "/examples/calibrate_known_truth_programme.toml");
  ASSERT_EQ(in.measurements.size(), 5u);
  EXPECT_EQ(in.measurements[2].key, "programme.SI");
  EXPECT_EQ(in.measurements[3].key, "programme.FRI");
  EXPECT_EQ(in.truth.size(), 2u);
  EXPECT_TRUE(ft4dem::ft4::indices_not_formed(ft4dem::ft4::read_ft4_config(in.base)).empty());
}

#include <gtest/gtest.h>

#include "core/vec3.hpp"

using ft4dem::Vec3;

TEST(Vec3, CrossProductIsRightHanded) {
  const Vec3 z = ft4dem::cross({1, 0, 0}, {0, 1, 0});
  EXPECT_EQ(z, Vec3(0, 0, 1));
}

TEST(Vec3, RotateQuarterTurnAboutZ) {
  const Vec3 r = ft4dem::rotate({1, 0, 0}, {0, 0, 1}, M_PI / 2);
  EXPECT_NEAR(r.x, 0.0, 1e-15);
  EXPECT_NEAR(r.y, 1.0, 1e-15);
  EXPECT_NEAR(r.z, 0.0, 1e-15);
}

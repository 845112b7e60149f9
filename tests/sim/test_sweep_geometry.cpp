// The default mount: multiples of 90 deg put the swept axes along ±g; the swept-about axis never
// sees gravity; |f| is always g.
#include <gtest/gtest.h>

#include "sim/sweep_geometry.hpp"

using tr::sim::specific_force;

TEST(SweepGeometry, ZSweepKeepsZHorizontal) {
  for (double a = 0; a < 360; a += 15) {
    const auto f = specific_force(a, 0, 9.8123);
    EXPECT_NEAR(f.z(), 0.0, 1e-12);
    EXPECT_NEAR(f.norm(), 9.8123, 1e-12);
  }
  EXPECT_NEAR(specific_force(0, 0, 9.8).x(), 9.8, 1e-12);
  EXPECT_NEAR(specific_force(90, 0, 9.8).y(), 9.8, 1e-12);
  EXPECT_NEAR(specific_force(180, 0, 9.8).x(), -9.8, 1e-12);
  EXPECT_NEAR(specific_force(270, 0, 9.8).y(), -9.8, 1e-12);
}

TEST(SweepGeometry, YSweepKeepsYHorizontal) {
  for (double a = 0; a < 360; a += 15) {
    const auto f = specific_force(a, 90, 9.8123);
    EXPECT_NEAR(f.y(), 0.0, 1e-12);
    EXPECT_NEAR(f.norm(), 9.8123, 1e-12);
  }
  EXPECT_NEAR(specific_force(90, 90, 9.8).z(), 9.8, 1e-12);
  EXPECT_NEAR(specific_force(270, 90, 9.8).z(), -9.8, 1e-12);
}

TEST(SweepGeometry, XSweepKeepsXHorizontal) {
  using tr::config::SweepAxis;
  for (double a = 0; a < 360; a += 15) {
    const auto f = specific_force(a, SweepAxis::X, 9.8123);
    EXPECT_EQ(f.x(), 0.0);
    EXPECT_NEAR(f.norm(), 9.8123, 1e-12);
  }
  EXPECT_NEAR(specific_force(0, SweepAxis::X, 9.8).y(), 9.8, 1e-12);
  EXPECT_NEAR(specific_force(90, SweepAxis::X, 9.8).z(), 9.8, 1e-12);
  EXPECT_NEAR(specific_force(180, SweepAxis::X, 9.8).y(), -9.8, 1e-12);
  EXPECT_NEAR(specific_force(270, SweepAxis::X, 9.8).z(), -9.8, 1e-12);
}

TEST(SweepGeometry, RemountedZAndYAgreeWithTheFlipAngles) {
  using tr::config::SweepAxis;
  for (double a = 0; a < 360; a += 15) {
    EXPECT_NEAR((specific_force(a, SweepAxis::Z, 9.8) - specific_force(a, 0.0, 9.8)).norm(), 0.0, 1e-12);
    EXPECT_NEAR((specific_force(a, SweepAxis::Y, 9.8) - specific_force(a, 90.0, 9.8)).norm(), 0.0, 1e-12);
  }
}

// Changeovers: the motor is off before anyone is asked; the flip axis turns to 0°/90°.
#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include <sstream>

#include "rig/changeover.hpp"
#include "rig/console_operator.hpp"
#include "sim/sim_operator.hpp"
#include "sim_axis_rig.hpp"

using namespace tr;
using config::SweepAxis;
using ::testing::HasSubstr;

TEST(RemountChangeover, DisablesTheMotorBeforeAskingThenRehomes) {
  test::SimAxisRig r(true);
  auto table = r.make_table();
  table->home();
  table->move_to(90);
  ASSERT_TRUE(r.enable_asserted());
  std::vector<bool> enabled_when_asked, driver_enabled_when_asked;
  sim::SimOperator op([&](const std::string&) {
    enabled_when_asked.push_back(r.enable_asserted());
    driver_enabled_when_asked.push_back(r.model->enabled());
  });
  auto co = rig::make_remount_changeover(*table, op);
  EXPECT_EQ(co->describe(), "remount by operator");

  co->prepare(SweepAxis::Y);
  ASSERT_EQ(op.instructions().size(), 1u);
  EXPECT_EQ(op.instructions()[0], rig::remount_instruction(SweepAxis::Y));
  EXPECT_THAT(op.instructions()[0], HasSubstr("DUTs' Y axis along the rotation axis"));
  EXPECT_EQ(enabled_when_asked, std::vector<bool>{false});
  EXPECT_EQ(driver_enabled_when_asked, std::vector<bool>{false});  // the driver saw it too
  EXPECT_TRUE(table->axis().homed());
  EXPECT_NEAR(table->angle_deg(), 0, 1e-9);  // homed again after the hands were in

  co->prepare(SweepAxis::Y);  // idempotent
  EXPECT_EQ(op.instructions().size(), 1u);
  co->prepare(SweepAxis::Z);
  ASSERT_EQ(op.instructions().size(), 2u);
  EXPECT_THAT(op.instructions()[1], HasSubstr("DUTs' Z axis"));
  co->prepare(SweepAxis::X);  // the third sweep: one more remount, same seam
  ASSERT_EQ(op.instructions().size(), 3u);
  EXPECT_EQ(op.instructions()[2],
            "Remount the fixture with the DUTs' X axis along the rotation axis (table motor is off)");
  EXPECT_EQ(r.model->steps_while_disabled(), 0);
}

TEST(RemountChangeover, RefusalIsARigFaultAndLeavesTheMotorOff) {
  test::SimAxisRig r(false);
  auto table = r.make_table();
  table->home();
  table->move_to(10);
  sim::SimOperator op;
  op.set_refuse(true);
  auto co = rig::make_remount_changeover(*table, op);
  EXPECT_THROW(co->prepare(SweepAxis::Y), rig::RigFault);
  EXPECT_FALSE(r.enable_asserted());
  op.set_refuse(false);
  co->prepare(SweepAxis::Y);  // asks again: the first was not done
  EXPECT_EQ(op.instructions().size(), 2u);
}

TEST(FlipChangeover, HomesOnFirstUseAndTurnsTo90ForY) {
  test::SimAxisRig r(true);
  r.cfg.name = "flip";
  r.world.initial_angle_deg = 45;  // on the step grid: commanded == true angle
  auto flip = r.make_table();
  auto co = rig::make_flip_changeover(*flip);
  EXPECT_EQ(co->describe(), "flip axis 'flip'");
  EXPECT_FALSE(flip->axis().homed());
  co->prepare(SweepAxis::Z);
  EXPECT_TRUE(flip->axis().homed());
  EXPECT_DOUBLE_EQ(flip->angle_deg(), 0);
  co->prepare(SweepAxis::Y);
  EXPECT_DOUBLE_EQ(flip->angle_deg(), 90);
  EXPECT_NEAR(std::remainder(r.true_angle() - 90, 360), 0, 1e-9);
  const long long edges = r.model->step_edges();
  co->prepare(SweepAxis::Y);  // idempotent: nothing moves
  EXPECT_EQ(r.model->step_edges(), edges);
  co->prepare(SweepAxis::Z);
  EXPECT_DOUBLE_EQ(flip->angle_deg(), 0);
  EXPECT_NEAR(std::remainder(r.true_angle(), 360), 0, 1e-9);  // approached from + again
  EXPECT_TRUE(r.enable_asserted());  // holds the fixture
}

TEST(FlipChangeover, WithoutHomeLineUsesThePowerUpPositionAsZ) {
  test::SimAxisRig r(false);
  r.world.initial_angle_deg = 0;
  auto flip = r.make_table();
  auto co = rig::make_flip_changeover(*flip);
  co->prepare(SweepAxis::Y);
  EXPECT_DOUBLE_EQ(flip->angle_deg(), 90);
  EXPECT_NEAR(r.true_angle(), 90, 1e-9);
}

// Turning about the DUTs' x axis never puts x on the rotation axis.
TEST(FlipChangeover, CannotReachTheXOrientation) {
  test::SimAxisRig r(false);
  r.world.initial_angle_deg = 0;
  auto flip = r.make_table();
  auto co = rig::make_flip_changeover(*flip);
  EXPECT_THROW(co->prepare(SweepAxis::X), rig::RigFault);
  EXPECT_DOUBLE_EQ(flip->angle_deg(), 0);  // nothing moved
}

TEST(ConsoleOperator, EnterConfirmsEofAndAbortRefuse) {
  std::istringstream in("\n  abort \n");
  std::ostringstream out;
  rig::ConsoleOperator op(in, out);
  EXPECT_NO_THROW(op.confirm("Remount it"));
  EXPECT_THAT(out.str(), HasSubstr(">>> OPERATOR: Remount it"));
  EXPECT_THROW(op.confirm("again"), rig::RigFault);
  try {
    op.confirm("once more");
    FAIL();
  } catch (const rig::RigFault& e) {
    EXPECT_THAT(e.what(), HasSubstr("operator input closed before confirming: once more"));
  }
}

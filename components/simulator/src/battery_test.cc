#include "saviour/simulator/battery.h"

#include <gtest/gtest.h>

namespace saviour::simulator {
namespace {

TEST(BatteryTest, IdleDrainMatchesPowerOverVoltage) {
  BatteryOptions options;
  Battery battery(options);
  EXPECT_DOUBLE_EQ(battery.fraction(), 1.0);
  EXPECT_DOUBLE_EQ(battery.voltage_v(), 12.8);
  battery.Drain(1.0, 0, 0);
  EXPECT_NEAR(battery.current_a(), 20.0 / 12.8, 1e-12);
  EXPECT_NEAR(battery.charge_ah(), 21.6 - 20.0 / 12.8 / 3600, 1e-12);
}

TEST(BatteryTest, MotionDrainsFaster) {
  Battery idle(BatteryOptions{}), moving(BatteryOptions{});
  for (int i = 0; i < 3600; ++i) {
    idle.Drain(1.0, 0, 0);
    moving.Drain(1.0, 0.7, 1.0);
  }
  EXPECT_LT(moving.charge_ah(), idle.charge_ah());
  // One hour idle: about 20 W / 12.7 V average.
  EXPECT_NEAR(21.6 - idle.charge_ah(), 20.0 / 12.7, 0.05);
  EXPECT_LT(idle.voltage_v(), 12.8);
}

TEST(BatteryTest, EmptiesAndStaysAtZero) {
  BatteryOptions options;
  options.capacity_ah = 0.01;
  Battery battery(options);
  for (int i = 0; i < 100; ++i) {
    battery.Drain(10.0, 0.7, 0);
  }
  EXPECT_TRUE(battery.empty());
  EXPECT_EQ(battery.charge_ah(), 0.0);
  EXPECT_EQ(battery.current_a(), 0.0);
  EXPECT_DOUBLE_EQ(battery.voltage_v(), 11.0);
}

}  // namespace
}  // namespace saviour::simulator

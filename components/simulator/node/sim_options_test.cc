#include "sim_options.h"

#include <gtest/gtest.h>

namespace saviour::simulator {
namespace {

TEST(SimOptionsTest, ParametersSetNestedFields) {
  dds::Parameters p;
  ASSERT_TRUE(p.SetFromArgument("laser.beams:=1081").ok());
  ASSERT_TRUE(p.SetFromArgument("laser.range_noise_stddev_m:=0.02").ok());
  ASSERT_TRUE(p.SetFromArgument("seed:=99").ok());
  ASSERT_TRUE(p.SetFromArgument("radio_enabled:=false").ok());
  ASSERT_TRUE(p.SetFromArgument("camera.width:=160").ok());
  ASSERT_TRUE(p.SetFromArgument("camera_enabled:=false").ok());
  auto o = SimulationOptionsFromParameters(p, {});
  ASSERT_TRUE(o.ok()) << o.status().message();
  EXPECT_EQ(o->laser.beams, 1081);
  EXPECT_EQ(o->laser.range_noise_stddev_m, 0.02);
  EXPECT_EQ(o->seed, 99u);
  EXPECT_FALSE(o->radio_enabled);
  EXPECT_EQ(o->camera.width, 160);
  EXPECT_FALSE(o->camera_enabled);
}

TEST(SimOptionsTest, UnknownWrongTypeOrInvalidParametersAreErrors) {
  dds::Parameters unknown;
  ASSERT_TRUE(unknown.SetFromArgument("laser.beam:=10").ok());
  auto o = SimulationOptionsFromParameters(unknown, {});
  ASSERT_FALSE(o.ok());
  EXPECT_EQ(o.status().message(), "unknown simulator parameter 'laser.beam'");

  dds::Parameters wrong;
  ASSERT_TRUE(wrong.SetFromArgument("laser.beams:=many").ok());
  EXPECT_FALSE(SimulationOptionsFromParameters(wrong, {}).ok());

  dds::Parameters invalid;
  ASSERT_TRUE(invalid.SetFromArgument("laser.beams:=2000").ok());
  o = SimulationOptionsFromParameters(invalid, {});
  ASSERT_FALSE(o.ok());
  EXPECT_EQ(o.status().message(), "laser.beams must be in 2..1081");
}

}  // namespace
}  // namespace saviour::simulator

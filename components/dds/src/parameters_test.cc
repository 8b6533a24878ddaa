#include "saviour/dds/parameters.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "saviour/dds/node.h"

namespace saviour::dds {
namespace {

std::string WriteTemp(const std::string& text) {
  char path[] = "/tmp/saviour_params_XXXXXX";
  const int fd = mkstemp(path);
  close(fd);
  std::ofstream(path) << text;
  return path;
}

TEST(ParametersTest, Ros2FileLayoutAndOverrides) {
  const std::string path = WriteTemp(
      "slam:\n  ros__parameters:\n    max_range_m: 20.0\n    laser: {beams: 181}\n"
      "other:\n  ros__parameters:\n    max_range_m: 5.0\n");
  Parameters p;
  ASSERT_TRUE(p.LoadFile(path, "slam").ok());
  EXPECT_DOUBLE_EQ(p.Get<double>("max_range_m", 0).value(), 20.0);
  EXPECT_EQ(p.Get<int>("laser.beams", 0).value(), 181);
  ASSERT_TRUE(p.SetFromArgument("max_range_m:=8.5").ok());
  EXPECT_DOUBLE_EQ(p.Get<double>("max_range_m", 0).value(), 8.5);
  EXPECT_EQ(p.Get<int>("missing", 42).value(), 42);
  std::remove(path.c_str());
}

TEST(ParametersTest, PlainMappingAndErrors) {
  const std::string path = WriteTemp("rate_hz: 10\nname: robot1\n");
  Parameters p;
  ASSERT_TRUE(p.LoadFile(path, "x").ok());
  EXPECT_EQ(p.Get<std::string>("name", "").value(), "robot1");
  auto bad = p.Get<int>("name", 0);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("parameter 'name'"), std::string::npos);
  EXPECT_FALSE(p.SetFromArgument("novalue").ok());
  EXPECT_FALSE(p.LoadFile("/nonexistent.yaml", "x").ok());
  std::remove(path.c_str());
}

TEST(ParametersTest, NodeArguments) {
  const char* argv[] = {"prog", "--name", "slam",       "--namespace",    "/robot1",     "--domain",
                        "12",   "-p",     "rate_hz:=5", "--use-sim-time", "--log-level", "debug"};
  auto options = ParseNodeArguments(12, argv, NodeOptions{});
  ASSERT_TRUE(options.ok()) << options.status().message();
  EXPECT_EQ(options->name, "slam");
  EXPECT_EQ(options->namespace_, "/robot1");
  EXPECT_EQ(options->domain_id, 12);
  EXPECT_TRUE(options->use_sim_time);
  EXPECT_EQ(options->parameters.Get<int>("rate_hz", 0).value(), 5);
  const char* bad[] = {"prog", "--domain", "999"};
  EXPECT_FALSE(ParseNodeArguments(3, bad, NodeOptions{}).ok());
  const char* unknown[] = {"prog", "--frobnicate"};
  auto u = ParseNodeArguments(2, unknown, NodeOptions{});
  ASSERT_FALSE(u.ok());
  EXPECT_NE(u.status().message().find("unknown argument '--frobnicate'"), std::string::npos);
}

}  // namespace
}  // namespace saviour::dds

namespace saviour::dds {
namespace {

TEST(ParameterBindingsTest, ReadsBoundFieldsAndRejectsUnknownNamesAndBadValues) {
  struct {
    double gain = 1.0;
    int beams = 181;
    bool enabled = false;
  } options;
  ParameterBindings bindings;
  bindings.Bind("field.gain", &options.gain);
  bindings.Bind("beams", &options.beams);
  bindings.Bind("enabled", &options.enabled);
  Parameters parameters;
  ASSERT_TRUE(parameters.SetFromArgument("field.gain:=2.5").ok());
  ASSERT_TRUE(parameters.SetFromArgument("enabled:=true").ok());
  ASSERT_TRUE(bindings.Apply(parameters, "test").ok());
  EXPECT_DOUBLE_EQ(options.gain, 2.5);
  EXPECT_EQ(options.beams, 181);
  EXPECT_TRUE(options.enabled);

  ASSERT_TRUE(parameters.SetFromArgument("gian:=3").ok());
  EXPECT_EQ(bindings.Apply(parameters, "test").message(), "unknown test parameter 'gian'");
  Parameters bad;
  ASSERT_TRUE(bad.SetFromArgument("beams:=many").ok());
  EXPECT_NE(bindings.Apply(bad, "test").message().find("parameter 'beams'"), std::string::npos);
}

}  // namespace
}  // namespace saviour::dds

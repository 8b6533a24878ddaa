#include "saviour/launch/launch_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace saviour::launch {
namespace {

namespace fs = std::filesystem;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

class LaunchFileTest : public ::testing::Test {
 protected:
  LaunchFileTest() {
    dir_ = fs::temp_directory_path() / ("launch_file_test_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  ~LaunchFileTest() override { fs::remove_all(dir_); }

  std::string Write(const std::string& name, const std::string& text) {
    const fs::path path = dir_ / name;
    std::ofstream(path) << text;
    return path.string();
  }
  Result<LaunchDescription> Load(const std::string& name, const std::string& text,
                                 std::map<std::string, std::string> arguments = {}) {
    LoadOptions options;
    options.arguments = std::move(arguments);
    return LoadLaunchFile(Write(name, text), options);
  }
  std::string ErrorOf(const std::string& text, std::map<std::string, std::string> arguments = {}) {
    Result<LaunchDescription> result = Load("bad.yaml", text, std::move(arguments));
    EXPECT_FALSE(result.ok());
    return result.status().message();
  }
  const ComponentSpec* Find(const LaunchDescription& description, const std::string& name) {
    for (const ComponentSpec& component : description.components) {
      if (component.name == name) return &component;
    }
    ADD_FAILURE() << "no component " << name;
    return nullptr;
  }

  fs::path dir_;
};

TEST_F(LaunchFileTest, ReadsComponentsWithEveryField) {
  Write("slam.params.yaml", "/**:\n  ros__parameters:\n    beams: 181\n");
  auto description = Load("mission.yaml", R"yaml(
arguments:
  world: {default: office, description: world name}
  base: 20
defaults:
  dds: fastdds
  env: {SAVIOUR_LOG_LEVEL: info}
components:
  - name: sim
    executable: /bin/sh
    args: [-c, "echo $(arg world)", "$(dir)/worlds/$(arg world).yaml"]
    domain: $(arg base)
    required: true
    output: screen
  - name: bag
    executable: sh
    dds: cyclonedds
    respawn: true
    respawn_delay: 0.5
    respawn_max: 3
    parameters: [slam.params.yaml, {rate: 2.5, name: "$(arg world)", topics: [/a, /b]}]
    env: {EXTRA: "1"}
    qos_file: qos.yaml
    wait_for: [{topic: /clock, timeout: 12}]
)yaml",
                          {{"world", "collapsed_building"}});
  ASSERT_TRUE(description.ok()) << description.status().message();
  EXPECT_EQ(description->arguments.at("world"), "collapsed_building");
  EXPECT_EQ(description->arguments.at("base"), "20");
  ASSERT_EQ(description->components.size(), 2u);
  const ComponentSpec& sim = description->components[0];
  EXPECT_EQ(sim.name, "sim");
  EXPECT_EQ(sim.executable, "/bin/sh");
  EXPECT_THAT(sim.arguments, ElementsAre("-c", "echo collapsed_building",
                                         (dir_ / "worlds/collapsed_building.yaml").string()));
  EXPECT_EQ(sim.domain, 20);
  EXPECT_TRUE(sim.required);
  EXPECT_EQ(sim.output, OutputMode::kScreen);
  EXPECT_EQ(sim.dds, "fastdds");
  EXPECT_EQ(sim.environment.at("SAVIOUR_LOG_LEVEL"), "info");
  EXPECT_EQ(sim.location.line, 9);

  const ComponentSpec& bag = description->components[1];
  EXPECT_EQ(fs::path(bag.executable).filename(), "sh");
  EXPECT_EQ(bag.dds, "cyclonedds");
  EXPECT_TRUE(bag.respawn);
  EXPECT_DOUBLE_EQ(bag.respawn_delay_s, 0.5);
  EXPECT_EQ(bag.respawn_max, 3);
  EXPECT_THAT(bag.parameter_files, ElementsAre((dir_ / "slam.params.yaml").string()));
  EXPECT_THAT(bag.inline_parameters_yaml, HasSubstr("ros__parameters"));
  EXPECT_THAT(bag.inline_parameters_yaml, HasSubstr("rate: 2.5"));
  EXPECT_THAT(bag.inline_parameters_yaml, HasSubstr("name: collapsed_building"));
  EXPECT_EQ(bag.environment.at("EXTRA"), "1");
  EXPECT_EQ(bag.environment.at("SAVIOUR_LOG_LEVEL"), "info");
  EXPECT_EQ(bag.qos_file, (dir_ / "qos.yaml").string());
  ASSERT_EQ(bag.wait_for.size(), 1u);
  EXPECT_EQ(bag.wait_for[0].topic, "/clock");
  EXPECT_EQ(bag.wait_for[0].domain, 0);
  EXPECT_DOUBLE_EQ(bag.wait_for[0].timeout_s, 12);
}

TEST_F(LaunchFileTest, RobotTemplateRepeatsWithIndexAndNamespace) {
  auto description = Load("robots.yaml", R"yaml(
arguments: {robots: 3, base: 30}
hosts: {station: {address: 10.0.0.1}, robot1: {}, robot2: {}, robot3: {}}
components:
  - {name: sim, executable: /bin/true, host: station, args: [--team, $(team)]}
robots: $(arg robots)
robot_template:
  host: $(robot)
  components:
    - name: slam
      executable: /bin/true
      args: [--robot, $(robot)]
      domain: $(eval $(arg base) + $(index))
    - group:
        namespace: tools
        components:
          - {name: probe, executable: /bin/true}
)yaml",
                          {{"robots", "3"}});
  ASSERT_TRUE(description.ok()) << description.status().message();
  ASSERT_EQ(description->components.size(), 7u);
  const ComponentSpec* slam2 = Find(description.value(), "robot2/slam");
  ASSERT_NE(slam2, nullptr);
  EXPECT_THAT(slam2->arguments, ElementsAre("--robot", "robot2"));
  EXPECT_EQ(slam2->domain, 32);
  EXPECT_EQ(slam2->host, "robot2");
  EXPECT_EQ(slam2->namespace_, "/robot2");
  const ComponentSpec* probe3 = Find(description.value(), "robot3/tools/probe");
  ASSERT_NE(probe3, nullptr);
  EXPECT_EQ(probe3->namespace_, "/robot3/tools");
  EXPECT_EQ(probe3->host, "robot3");
  EXPECT_EQ(Find(description.value(), "sim")->host, "station");
  // $(team) lists the robots everywhere in the file, before the template too.
  EXPECT_THAT(Find(description.value(), "sim")->arguments,
              ElementsAre("--team", "robot1,robot2,robot3"));
}

TEST_F(LaunchFileTest, RobotsGoToTheHostNamedAfterThemOrEverywhere) {
  // robot1 and robot2 have hosts of their own, robot3 has none; the file's default host is the
  // station's side only.
  auto description = Load("hosts.yaml", R"yaml(
hosts: {station: {}, robot1: {}, robot2: {}}
defaults: {host: station}
components:
  - {name: sim, executable: /bin/true}
robots: 3
robot_template:
  components:
    - {name: slam, executable: /bin/true}
)yaml",
                          {});
  ASSERT_TRUE(description.ok()) << description.status().message();
  EXPECT_EQ(Find(description.value(), "sim")->host, "station");
  EXPECT_EQ(Find(description.value(), "robot1/slam")->host, "robot1");
  EXPECT_EQ(Find(description.value(), "robot2/slam")->host, "robot2");
  EXPECT_EQ(Find(description.value(), "robot3/slam")->host, "");
}

TEST_F(LaunchFileTest, EnabledLeavesComponentsOutAndRunDirNamesTheRunsFolder) {
  const std::string text = R"yaml(
arguments: {record: "true"}
components:
  - {name: recorder, executable: /bin/true, enabled: $(arg record), args: [-o, $(run_dir)/m.mcap]}
  - {name: sim, executable: /bin/true}
)yaml";
  LoadOptions options;
  options.run_dir = "/tmp/run7";
  auto on = LoadLaunchFile(Write("rec.yaml", text), options);
  ASSERT_TRUE(on.ok()) << on.status().message();
  ASSERT_EQ(on->components.size(), 2u);
  EXPECT_THAT(on->components[0].arguments, ElementsAre("-o", "/tmp/run7/m.mcap"));
  options.arguments = {{"record", "false"}};
  auto off = LoadLaunchFile(Write("rec.yaml", text), options);
  ASSERT_TRUE(off.ok()) << off.status().message();
  ASSERT_EQ(off->components.size(), 1u);
  EXPECT_EQ(off->components[0].name, "sim");
  // Without a run folder (e.g. a library user), $(run_dir) is an error, not an empty path.
  EXPECT_NE(ErrorOf(text).find("no run folder"), std::string::npos);
}

TEST_F(LaunchFileTest, IncludesPassArgumentsAndKeepTheirOwnDirectory) {
  fs::create_directories(dir_ / "parts");
  Write("parts/station.yaml", R"yaml(
arguments: {port: {default: 8080}, label: null}
components:
  - name: station_$(arg label)
    executable: /bin/true
    args: [--port, $(arg port), --dir, $(dir)]
)yaml");
  auto description = Load("top.yaml", R"yaml(
arguments: {label: main}
components:
  - group:
      namespace: /ops
      host: ""
      components:
        - include: parts/station.yaml
          arguments: {label: $(arg label), port: 9000}
)yaml");
  ASSERT_TRUE(description.ok()) << description.status().message();
  const ComponentSpec* station = Find(description.value(), "ops/station_main");
  ASSERT_NE(station, nullptr);
  EXPECT_THAT(station->arguments,
              ElementsAre("--port", "9000", "--dir", (dir_ / "parts").string()));
}

TEST_F(LaunchFileTest, DiscoverySettingsAreRead) {
  auto description = Load("hosts.yaml", R"yaml(
hosts: {station: {address: 10.1.0.1}, robot1: {address: 10.1.0.2}}
discovery: {mode: server, server: station, port: 11999, transport: udp}
shutdown_timeout: 2.5
components:
  - {name: a, executable: /bin/true, host: robot1}
)yaml");
  ASSERT_TRUE(description.ok()) << description.status().message();
  EXPECT_EQ(description->discovery.mode, DiscoverySpec::Mode::kServer);
  EXPECT_EQ(description->discovery.server_host, "station");
  EXPECT_EQ(description->discovery.server_port, 11999);
  EXPECT_TRUE(description->discovery.udp_only);
  EXPECT_DOUBLE_EQ(description->shutdown_timeout_s, 2.5);
}

TEST_F(LaunchFileTest, MalformedYamlNamesFileAndLine) {
  EXPECT_THAT(ErrorOf("components:\n  - name: a\n    executable: [unclosed\n"),
              HasSubstr("bad.yaml:4:1: not valid YAML"));
  EXPECT_THAT(ErrorOf("- just\n- a list\n"), HasSubstr("expected a mapping at the top level"));
}

TEST_F(LaunchFileTest, EveryMistakeIsReportedWithItsLocation) {
  EXPECT_THAT(ErrorOf("components:\n  - {name: a, executable: /bin/true, colour: red}\n"),
              HasSubstr("bad.yaml:2:38: unknown key 'colour'"));
  EXPECT_THAT(ErrorOf("componets: []\n"), HasSubstr("bad.yaml:1:1: unknown key 'componets'"));
  EXPECT_THAT(ErrorOf("components:\n  - {executable: /bin/true}\n"),
              HasSubstr("bad.yaml:2:5: a component needs a 'name'"));
  EXPECT_THAT(ErrorOf("components:\n  - {name: a}\n"), HasSubstr("needs an 'executable'"));
  EXPECT_THAT(ErrorOf("components:\n  - {name: a, executable: no-such-program-xyz}\n"),
              HasSubstr("bad.yaml:2:27: unknown executable 'no-such-program-xyz'"));
  EXPECT_THAT(ErrorOf("components:\n  - {name: a, executable: /bin/true}\n"
                      "  - {name: a, executable: /bin/true}\n"),
              HasSubstr("bad.yaml:3:12: duplicate component name 'a' (first at"));
  EXPECT_THAT(ErrorOf("robots: 2\nrobot_template:\n  namespace: /same\n  components:\n"
                      "    - {name: a, executable: /bin/true}\n"),
              HasSubstr("duplicate component name 'same/a'"));
  EXPECT_THAT(ErrorOf("arguments: {world: null}\ncomponents: []\n"),
              HasSubstr("argument 'world' has no default; pass world:=VALUE"));
  EXPECT_THAT(ErrorOf("components:\n  - {name: a, executable: /bin/true}\n", {{"robts", "2"}}),
              HasSubstr("unknown argument 'robts' on the command line"));
  EXPECT_THAT(ErrorOf("components:\n  - {name: a, executable: /bin/true, domain: 300}\n"),
              HasSubstr("domain 300 is out of range 0..232"));
  EXPECT_THAT(ErrorOf("components:\n  - {name: a, executable: /bin/true, domain: two}\n"),
              HasSubstr("domain 'two': expected an integer"));
  EXPECT_THAT(ErrorOf("components:\n  - {name: a, executable: /bin/true, dds: opendds}\n"),
              HasSubstr("dds 'opendds': expected fastdds or cyclonedds"));
  EXPECT_THAT(ErrorOf("components:\n  - {name: a, executable: /bin/true, respawn: yes please}\n"),
              HasSubstr("expected true or false"));
  EXPECT_THAT(
      ErrorOf("components:\n  - {name: a, executable: /bin/true, required: true, respawn: true}\n"),
      HasSubstr("'required' and 'respawn' exclude each other"));
  EXPECT_THAT(ErrorOf("components:\n  - {name: a, executable: /bin/true, on_shutdown: true, "
                      "respawn: true}\n"),
              HasSubstr("an 'on_shutdown' component can be neither 'required' nor 'respawn'"));
  EXPECT_THAT(ErrorOf("hosts: {station: {}}\ncomponents:\n"
                      "  - {name: a, executable: /bin/true, host: robot9}\n"),
              HasSubstr("host 'robot9' is not under 'hosts:'"));
  EXPECT_THAT(ErrorOf("components:\n  - {name: a, executable: /bin/true, args: $(arg x)}\n"),
              HasSubstr("'args' must be a list"));
  EXPECT_THAT(ErrorOf("components:\n  - {name: a, executable: /bin/true, args: [$(arg x)]}\n"),
              HasSubstr("no launch argument 'x'"));
  EXPECT_THAT(
      ErrorOf("components:\n  - {name: a, executable: /bin/true, parameters: [nope.yaml]}\n"),
      HasSubstr("does not exist"));
  EXPECT_THAT(
      ErrorOf("components:\n  - {name: a, executable: /bin/true, wait_for: [{topic: c}]}\n"),
      HasSubstr("must be absolute"));
  EXPECT_THAT(ErrorOf("components:\n  - include: missing.yaml\n"),
              HasSubstr("missing.yaml: cannot open launch file"));
  EXPECT_THAT(ErrorOf("robots: 2\n"), HasSubstr("'robots: N' needs a 'robot_template'"));
  EXPECT_THAT(ErrorOf("robots: 99\nrobot_template: {components: []}\n"),
              HasSubstr("robots 99 is out of range 0..64"));
  EXPECT_THAT(ErrorOf("components: []\n"), HasSubstr("no components to launch"));
}

TEST_F(LaunchFileTest, DiscoveryMistakes) {
  EXPECT_THAT(ErrorOf("discovery: {mode: carrier_pigeon}\ncomponents: []\n"),
              HasSubstr("expected multicast, static_peers or server"));
  EXPECT_THAT(ErrorOf("discovery: {mode: server}\ncomponents: []\n"),
              HasSubstr("needs 'server: HOST'"));
  EXPECT_THAT(ErrorOf("hosts: {a: {}}\ndiscovery: {mode: static_peers}\n"
                      "components: [{name: x, executable: /bin/true}]\n"),
              HasSubstr("host 'a' needs an 'address'"));
  EXPECT_THAT(ErrorOf("hosts: {a: {address: 10.0.0.1}}\ndiscovery: {mode: server, server: a}\n"
                      "components: [{name: x, executable: /bin/true, dds: cyclonedds}]\n"),
              HasSubstr("cannot use the Fast DDS discovery server"));
  EXPECT_THAT(ErrorOf("discovery: {transport: udp, shm_segment_mb: 256}\ncomponents: []\n"),
              HasSubstr("which 'transport: udp' leaves out"));
  EXPECT_THAT(ErrorOf("discovery: {shm_port_queue: 2}\ncomponents: []\n"),
              HasSubstr("shm_port_queue"));
  EXPECT_THAT(ErrorOf("discovery: {shm_segment_mb: lots}\ncomponents: []\n"),
              HasSubstr("shm_segment_mb"));
}

TEST_F(LaunchFileTest, SharedMemorySizesAreRead) {
  auto description = Load("record.yaml", R"yaml(
discovery: {shm_segment_mb: 256, shm_port_queue: 32768}
components:
  - {name: a, executable: /bin/true}
)yaml");
  ASSERT_TRUE(description.ok()) << description.status().message();
  EXPECT_EQ(description->discovery.shm_segment_mb, 256);
  EXPECT_EQ(description->discovery.shm_port_queue, 32768);
  EXPECT_FALSE(description->discovery.udp_only);
}

TEST_F(LaunchFileTest, IncludeErrorsSayWhereTheyWereIncluded) {
  Write("inner.yaml", "components:\n  - {name: a, executable: /bin/true, bogus: 1}\n");
  const std::string message = ErrorOf("components:\n  - include: inner.yaml\n");
  EXPECT_THAT(message, HasSubstr("inner.yaml:2:38: unknown key 'bogus'"));
  EXPECT_THAT(message, HasSubstr("included from"));
  Write("loop.yaml", "components:\n  - include: loop.yaml\n");
  LoadOptions options;
  EXPECT_THAT(LoadLaunchFile((dir_ / "loop.yaml").string(), options).status().message(),
              HasSubstr("nested too deeply"));
}

TEST(ParseArgumentAssignmentsTest, SplitsNameAndValue) {
  auto arguments = ParseArgumentAssignments({"robots:=4", "world:=a:=b", "empty:="});
  ASSERT_TRUE(arguments.ok());
  EXPECT_EQ(arguments->at("robots"), "4");
  EXPECT_EQ(arguments->at("world"), "a:=b");
  EXPECT_EQ(arguments->at("empty"), "");
  EXPECT_FALSE(ParseArgumentAssignments({"robots=4"}).ok());
  EXPECT_FALSE(ParseArgumentAssignments({":=4"}).ok());
}

TEST_F(LaunchFileTest, OneSecurityFieldGivesEveryComponentItsEnclave) {
  auto description = Load("secure.yaml", R"yaml(
arguments:
  secure: true
security: {enabled: $(arg secure), keystore: $(dir)/keys, create: true}
components:
  - {name: sim, executable: /bin/true}
  - {name: tool, executable: /bin/true, enclave: /station/operator}
robots: 1
robot_template:
  components:
    - {name: slam, executable: /bin/true}
)yaml");
  ASSERT_TRUE(description.ok()) << description.status().message();
  EXPECT_TRUE(description->security.enabled);
  EXPECT_TRUE(description->security.create);
  EXPECT_EQ(description->security.keystore, (dir_ / "keys").string());
  const ComponentSpec* sim = Find(description.value(), "sim");
  ASSERT_NE(sim, nullptr);
  EXPECT_EQ(sim->enclave, "/sim");
  EXPECT_EQ(sim->environment.at("SAVIOUR_ENCLAVE"), "/sim");
  EXPECT_EQ(sim->environment.at("SAVIOUR_KEYSTORE"), (dir_ / "keys").string());
  EXPECT_EQ(Find(description.value(), "tool")->environment.at("SAVIOUR_ENCLAVE"),
            "/station/operator");
  EXPECT_EQ(Find(description.value(), "robot1/slam")->environment.at("SAVIOUR_ENCLAVE"),
            "/robot1/slam");

  LoadOptions plain;
  plain.arguments = {{"secure", "false"}};
  auto off = LoadLaunchFile((dir_ / "secure.yaml").string(), plain);
  ASSERT_TRUE(off.ok()) << off.status().message();
  EXPECT_FALSE(off->security.enabled);
  EXPECT_EQ(Find(off.value(), "sim")->environment.count("SAVIOUR_KEYSTORE"), 0u);
}

TEST_F(LaunchFileTest, MalformedSecurityIsAnErrorWithItsPlace) {
  EXPECT_THAT(ErrorOf("security: {create: true}\ncomponents: []\n"),
              HasSubstr("'security' needs 'keystore: DIR'"));
  EXPECT_THAT(ErrorOf("security: {keystore: k, crate: true}\n"), HasSubstr("unknown key 'crate'"));
  EXPECT_THAT(ErrorOf("security: {keystore: k, create: maybe}\n"), HasSubstr("create"));
  EXPECT_THAT(ErrorOf("components:\n  - {name: a, executable: /bin/true, enclave: robot1}\n"),
              HasSubstr("enclave 'robot1'"));
}

}  // namespace
}  // namespace saviour::launch

namespace saviour::launch {
namespace {

// Every launch file we ship reads without an error (executables are checked by the missions'
// own tests).
TEST(ShippedLaunchFilesTest, EveryFileInLaunchConfigsLoads) {
  int files = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(SAVIOUR_SOURCE_DIR) + "/launch_configs")) {
    const std::string path = entry.path().string();
    if (entry.path().extension() != ".yaml") continue;
    std::ifstream in(path);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    // Launch files are the ones with components; qos.yaml, routing.yaml and worlds are not.
    if (text.find("components:") == std::string::npos) continue;
    LoadOptions options;
    options.check_executables = false;
    options.run_dir = "/tmp/shipped";
    auto description = LoadLaunchFile(path, options);
    EXPECT_TRUE(description.ok()) << path << ": " << description.status().message();
    ++files;
  }
  EXPECT_GE(files, 5);
}

}  // namespace
}  // namespace saviour::launch

#include "saviour/launch/supervisor.h"

#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

namespace saviour::launch {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A killed process whose parent died is a zombie until init reaps it: that counts as gone.
bool Alive(pid_t pid) {
  if (kill(pid, 0) != 0) return false;
  const std::string stat = ReadFile("/proc/" + std::to_string(pid) + "/stat");
  const size_t end = stat.rfind(')');
  return end != std::string::npos && end + 2 < stat.size() && stat[end + 2] != 'Z';
}

class SupervisorTest : public ::testing::Test {
 protected:
  SupervisorTest() {
    dir_ = fs::temp_directory_path() / ("supervisor_test_" + std::to_string(getpid()));
    fs::create_directories(dir_);
    output_path_ = dir_ / "screen.txt";
    output_fd_ = open(output_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    description_.shutdown_timeout_s = 0.3;
    description_.file = "test.yaml";
  }
  ~SupervisorTest() override {
    close(output_fd_);
    fs::remove_all(dir_);
  }

  ComponentSpec& Add(const std::string& name, const std::string& script) {
    ComponentSpec component;
    component.name = name;
    component.executable = "/bin/sh";
    component.arguments = {"-c", script};
    description_.components.push_back(component);
    return description_.components.back();
  }
  SupervisorOptions Options() {
    SupervisorOptions options;
    options.run_dir = dir_.string();
    options.output_fd = output_fd_;
    return options;
  }
  std::string Screen() { return ReadFile(output_path_); }
  pid_t PidFrom(const std::string& file) {
    std::ifstream in(dir_ / file);
    pid_t pid = -1;
    in >> pid;
    return pid;
  }

  fs::path dir_, output_path_;
  int output_fd_ = -1;
  LaunchDescription description_;
};

TEST_F(SupervisorTest, PrefixesOutputAndWritesOneLogPerComponent) {
  Add("talker", "echo hello; echo problem >&2; printf 'no newline'");
  ComponentSpec& quiet = Add("quiet", "echo only in the log");
  quiet.output = OutputMode::kLog;
  quiet.namespace_ = "/robot1";
  quiet.name = "robot1/quiet";
  Supervisor supervisor(description_, Options());
  EXPECT_EQ(supervisor.Run(), 0);
  const std::string screen = Screen();
  EXPECT_THAT(screen, HasSubstr("[talker] hello\n"));
  EXPECT_THAT(screen, HasSubstr("[talker] problem\n"));
  EXPECT_THAT(screen, HasSubstr("[talker] no newline\n"));
  EXPECT_THAT(screen, ::testing::Not(HasSubstr("[robot1/quiet] only in the log")));
  EXPECT_EQ(ReadFile(dir_ / "talker.log"), "hello\nproblem\nno newline\n");
  EXPECT_EQ(ReadFile(dir_ / "robot1.quiet.log"), "only in the log\n");
  EXPECT_THAT(ReadFile(dir_ / "launch.log"), HasSubstr("every component has ended"));
}

TEST_F(SupervisorTest, PassesEnvironmentDomainVendorAndParameters) {
  ComponentSpec& component = Add("env",
                                 "echo \"$SAVIOUR_DDS $SAVIOUR_DOMAIN_ID $SAVIOUR_NAMESPACE "
                                 "$GREETING\"; echo \"args: $0 $1 $2\"");
  component.arguments.push_back("zero");
  component.dds = "cyclonedds";
  component.domain = 42;
  component.namespace_ = "/robot7";
  component.environment["GREETING"] = "hi";
  component.inline_parameters_yaml = "/**:\n  ros__parameters:\n    rate: 2\n";
  Supervisor supervisor(description_, Options());
  EXPECT_EQ(supervisor.Run(), 0);
  EXPECT_THAT(Screen(), HasSubstr("[env] cyclonedds 42 /robot7 hi\n"));
  EXPECT_THAT(Screen(),
              HasSubstr("args: zero --params-file " + (dir_ / "env.params.yaml").string()));
  EXPECT_THAT(ReadFile(dir_ / "env.params.yaml"), HasSubstr("rate: 2"));
}

TEST_F(SupervisorTest, RespawnsUpToTheLimitThenGivesUp) {
  ComponentSpec& flaky = Add("flaky", "echo run; exit 3");
  flaky.respawn = true;
  flaky.respawn_delay_s = 0.05;
  flaky.respawn_max = 2;
  Supervisor supervisor(description_, Options());
  EXPECT_EQ(supervisor.Run(), 1);  // it never ended with 0
  EXPECT_EQ(supervisor.starts("flaky"), 3);
  EXPECT_THAT(Screen(), HasSubstr("respawn 2/2"));
  EXPECT_THAT(Screen(), HasSubstr("no respawn left: 2 done"));
}

TEST_F(SupervisorTest, RequiredExitEndsTheLaunchAndStopsTheOthers) {
  Add("worker", "echo $$ > " + (dir_ / "worker.pid").string() + "; exec sleep 60");
  ComponentSpec& boss = Add("boss", "sleep 0.5; exit 4");
  boss.required = true;
  Supervisor supervisor(description_, Options());
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(supervisor.Run(), 4);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(30));
  EXPECT_THAT(Screen(), HasSubstr("required component boss exited with code 4"));
  const pid_t worker = PidFrom("worker.pid");
  ASSERT_GT(worker, 0);
  EXPECT_FALSE(Alive(worker));
}

TEST_F(SupervisorTest, OnShutdownComponentsRunAfterEveryOtherHasEnded) {
  Add("worker", "exec sleep 60");
  ComponentSpec& boss = Add("boss", "sleep 0.3; touch " + (dir_ / "boss.done").string());
  boss.required = true;
  // It sees what the others left behind, and only after they are gone.
  ComponentSpec& report =
      Add("report", "test -e " + (dir_ / "boss.done").string() + " && test -e " +
                        (dir_ / "components.json").string() + " && echo report written");
  report.on_shutdown = true;
  Supervisor supervisor(description_, Options());
  EXPECT_EQ(supervisor.Run(), 0);
  EXPECT_EQ(supervisor.starts("report"), 1);
  EXPECT_THAT(Screen(), HasSubstr("running the on_shutdown components: report"));
  EXPECT_THAT(Screen(), HasSubstr("[report] report written"));
  EXPECT_THAT(Screen(), HasSubstr("report exited with code 0"));
}

TEST_F(SupervisorTest, AFailingOnShutdownComponentFailsTheLaunch) {
  Add("worker", "true");
  ComponentSpec& report = Add("report", "exit 2");
  report.on_shutdown = true;
  Supervisor supervisor(description_, Options());
  EXPECT_EQ(supervisor.Run(), 1);
}

TEST_F(SupervisorTest, WritesEachComponentsCpuAndMemory) {
  // A busy loop of about 0.3 s of CPU, and an idle sleeper.
  Add("busy", "i=0; while [ $i -lt 200000 ]; do i=$((i+1)); done");
  Add("idle", "sleep 0.2");
  Supervisor supervisor(description_, Options());
  EXPECT_EQ(supervisor.Run(), 0);
  const nlohmann::json usage = nlohmann::json::parse(ReadFile(dir_ / "components.json"));
  ASSERT_EQ(usage["components"].size(), 2u);
  const nlohmann::json& busy = usage["components"][0];
  const nlohmann::json& idle = usage["components"][1];
  EXPECT_EQ(busy["name"], "busy");
  EXPECT_EQ(busy["exit_code"], 0);
  EXPECT_GT(busy["peak_rss_mb"].get<double>(), 0.0);
  // CPU time, not wall time: the loop uses some, the sleeper next to none.
  EXPECT_GT(busy["cpu_s"].get<double>(), idle["cpu_s"].get<double>());
  EXPECT_GT(idle["run_s"].get<double>(), 0.1);
  EXPECT_THAT(Screen(), ::testing::ContainsRegex("busy exited with code 0 \\(cpu [0-9.]+ s, peak "
                                                 "memory [0-9]+ MB\\)"));
}

TEST_F(SupervisorTest, EscalatesToSigkillForProcessesThatIgnoreSignals) {
  // The stubborn one and its child (the sleep) ignore SIGINT and SIGTERM.
  Add("stubborn", "trap '' INT TERM; echo $$ > " + (dir_ / "stubborn.pid").string() +
                      "; sleep 60 & echo $! > " + (dir_ / "child.pid").string() + "; wait");
  // The boss ends the launch only once the stubborn one has set its traps and started its
  // child, however slowly a loaded machine starts shells.
  ComponentSpec& boss =
      Add("boss", "while [ ! -s " + (dir_ / "child.pid").string() + " ]; do sleep 0.05; done");
  boss.required = true;
  Supervisor supervisor(description_, Options());
  EXPECT_EQ(supervisor.Run(), 0);
  EXPECT_THAT(Screen(), HasSubstr("stubborn still running; sending SIGTERM"));
  EXPECT_THAT(Screen(), HasSubstr("stubborn still running; sending SIGKILL"));
  for (const char* file : {"stubborn.pid", "child.pid"}) {
    const pid_t pid = PidFrom(file);
    ASSERT_GT(pid, 0) << file;
    // kill() returns before the killed process is gone: give the kernel a moment.
    for (int i = 0; i < 100 && Alive(pid); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    EXPECT_FALSE(Alive(pid)) << file;
  }
}

TEST_F(SupervisorTest, SigintStopsEverythingCleanly) {
  Add("a", "exec sleep 60");
  Add("b", "trap 'echo bye; exit 0' INT; sleep 60 & wait");
  // Block the signals before any thread exists, so the sender thread inherits the mask and
  // the process-directed SIGINT waits for the supervisor's signalfd.
  sigset_t signals, previous;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGCHLD);
  pthread_sigmask(SIG_BLOCK, &signals, &previous);
  std::thread sender([] {
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    kill(getpid(), SIGINT);
  });
  Supervisor supervisor(description_, Options());
  const int code = supervisor.Run();
  sender.join();
  pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  EXPECT_EQ(code, 0);
  EXPECT_THAT(Screen(), HasSubstr("received SIGINT; stopping"));
  EXPECT_THAT(Screen(), HasSubstr("[b] bye"));
}

class CountingWatcher : public TopicWatcher {
 public:
  explicit CountingWatcher(int polls_until_seen) : remaining_(polls_until_seen) {}
  bool WriterSeen(const std::string& topic, int domain, const std::string& vendor) override {
    last_topic = topic;
    last_domain = domain;
    last_vendor = vendor;
    return --remaining_ <= 0;
  }
  std::string last_topic;
  int last_domain = -1;
  std::string last_vendor;

 private:
  int remaining_;
};

TEST_F(SupervisorTest, WaitForHoldsBackTheComponentAndTheOnesAfterIt) {
  const std::string order = (dir_ / "order.txt").string();
  Add("first", "echo first >> " + order);
  ComponentSpec& second = Add("second", "echo second >> " + order);
  second.wait_for.push_back({"/clock", 17, 30});
  second.dds = "cyclonedds";
  Add("third", "echo third >> " + order);
  CountingWatcher watcher(5);
  SupervisorOptions options = Options();
  options.topic_watcher = &watcher;
  Supervisor supervisor(description_, options);
  EXPECT_EQ(supervisor.Run(), 0);
  const std::string screen = Screen();
  ASSERT_NE(screen.find("started second"), std::string::npos);
  EXPECT_LT(screen.find("started first"), screen.find("started second"));
  EXPECT_LT(screen.find("started second"), screen.find("started third"));
  EXPECT_EQ(ReadFile(order).size(), std::string("first\nsecond\nthird\n").size());
  EXPECT_EQ(watcher.last_topic, "/clock");
  EXPECT_EQ(watcher.last_domain, 17);
  EXPECT_EQ(watcher.last_vendor, "cyclonedds");
}

TEST_F(SupervisorTest, WaitForTimeoutEndsTheLaunchWithAnError) {
  Add("runner", "exec sleep 60");
  ComponentSpec& waiting = Add("waiting", "echo never");
  waiting.wait_for.push_back({"/never", 3, 0.3});
  CountingWatcher watcher(1000000);
  SupervisorOptions options = Options();
  options.topic_watcher = &watcher;
  Supervisor supervisor(description_, options);
  EXPECT_EQ(supervisor.Run(), 1);
  EXPECT_THAT(Screen(), HasSubstr("waiting: no writer of /never in domain 3"));
  EXPECT_THAT(Screen(), ::testing::Not(HasSubstr("[waiting] never")));
  EXPECT_EQ(supervisor.starts("waiting"), 0);
}

TEST_F(SupervisorTest, OnlyTheChosenHostsComponentsStart) {
  Add("here", "echo here").host = "robot1";
  Add("there", "echo there").host = "station";
  Add("everywhere", "echo everywhere");
  SupervisorOptions options = Options();
  options.host = "robot1";
  Supervisor supervisor(description_, options);
  EXPECT_EQ(supervisor.Run(), 0);
  EXPECT_THAT(Screen(), HasSubstr("[here] here"));
  EXPECT_THAT(Screen(), HasSubstr("[everywhere] everywhere"));
  EXPECT_THAT(Screen(), ::testing::Not(HasSubstr("[there]")));
}

TEST_F(SupervisorTest, AMissingExecutableIsReportedNotFatal) {
  ComponentSpec& broken = Add("broken", "");
  broken.executable = (dir_ / "not-there").string();
  broken.arguments.clear();
  Supervisor supervisor(description_, Options());
  EXPECT_EQ(supervisor.Run(), 1);
  EXPECT_THAT(Screen(), HasSubstr("[broken] exec failed: No such file or directory"));
  EXPECT_THAT(Screen(), HasSubstr("broken exited with code 127"));
}

}  // namespace
}  // namespace saviour::launch

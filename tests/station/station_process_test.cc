// saviour station as a process: its command line refuses bad input with a clear message and
// the right exit code, it serves its page on a real port, and SIGINT stops it cleanly with its
// summary. Domain 89, HTTP ports 18094-18095 (this component's test range).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <csignal>

#include "subprocess.h"

namespace {

using saviour::testing::RunProcess;
using saviour::testing::Subprocess;
using ::testing::HasSubstr;
using namespace std::chrono_literals;

const std::string kSaviour = std::string(SAVIOUR_BIN_DIR) + "/saviour";

TEST(StationProcessTest, BadArgumentsAreClearErrors) {
  struct Case {
    std::vector<std::string> args;
    int code;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"--robots", "robot1", "--direct", "robot1=abc"}, 2, "is not a domain id"},
      {{"--robots", "robot1", "--direct", "robot1"}, 2, "robot=domain pairs"},
      {{"--robots", "robot1", "--direct", "robot7=12"}, 1, "not in --robots"},
      {{"--robots", "robot1", "--http", "nowhere"}, 2, "ADDRESS:PORT"},
      {{"--robots", "robot1", "--http", "127.0.0.1:99999"}, 2, "bad port"},
      {{"--robots", "robot1", "--http", "300.1.1.1:18094"}, 1, "bad address"},
      {{"--robots", "robot1", "--web-root", "/nonexistent", "--http", "127.0.0.1:18094"},
       1,
       "no index.html"},
      {{"--robots", "robot1", "--bogus-flag"}, 2, "bogus"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> argv = {kSaviour, "station", "run", "--domain", "89"};
    argv.insert(argv.end(), c.args.begin(), c.args.end());
    const auto result = RunProcess(argv, 60s);
    EXPECT_EQ(result.exit_code, c.code) << c.args.back() << "\n" << result.out << result.err;
    EXPECT_THAT(result.err + result.out, HasSubstr(c.message)) << c.args.back();
  }
}

TEST(StationProcessTest, ServesThePageAndStopsOnSigint) {
  Subprocess station({kSaviour, "station", "run", "--domain", "89", "--robots", "robot1,robot2",
                      "--http", "127.0.0.1:18095", "--photos-dir", "/tmp/station_process_test"});
  ASSERT_TRUE(station.WaitForOutput("web interface at http://127.0.0.1:18095/", 60s))
      << station.out() << station.err();
  // A second station on the same port says why it cannot start.
  const auto second = RunProcess({kSaviour, "station", "run", "--domain", "89", "--robots",
                                  "robot1", "--http", "127.0.0.1:18095"},
                                 60s);
  EXPECT_EQ(second.exit_code, 1);
  EXPECT_THAT(second.err, HasSubstr("cannot listen on 127.0.0.1:18095"));
  // On another address without a token the page is read-only, and it says so.
  Subprocess open_station({kSaviour, "station", "run", "--domain", "89", "--robots", "robot1",
                           "--http", "0.0.0.0:18094"});
  ASSERT_TRUE(open_station.WaitForOutput("web interface", 60s)) << open_station.err();
  open_station.Signal(SIGINT);
  EXPECT_EQ(open_station.Wait(30s), 0);
  EXPECT_THAT(open_station.err(), HasSubstr("without --token: the page is read-only"));
  station.Signal(SIGINT);
  EXPECT_EQ(station.Wait(30s), 0) << station.err();
  EXPECT_THAT(station.out(), HasSubstr("bad inputs 0"));
}

}  // namespace

// Fast DDS <-> Cyclone DDS on the wire, for every type in idl/: one vendor's wire_fixture
// publishes a filled sample of each type (reliable, transient-local), the other vendor's
// wire_reader joins afterwards, and every field must arrive with the value that was sent.
#include <gtest/gtest.h>

#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "subprocess.h"

namespace {

using namespace std::chrono_literals;
using saviour::testing::RunProcess;
using saviour::testing::Subprocess;

const std::string kTests = SAVIOUR_TEST_BIN_DIR;

std::map<std::string, nlohmann::json> ParseLines(const std::string& out, const char* field) {
  std::map<std::string, nlohmann::json> by_type;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] != '{') continue;
    auto j = nlohmann::json::parse(line);
    by_type[j["type"]] = j[field];
  }
  return by_type;
}

void CheckEveryType(const std::string& writer_vendor, const std::string& reader_vendor,
                    const std::string& domain) {
  Subprocess fixture({kTests + "/wire_fixture", "--dds", writer_vendor, "--domain", domain});
  ASSERT_TRUE(fixture.WaitForOutput("ready", 30s)) << fixture.err();
  const auto expected = ParseLines(fixture.out(), "expected");
  ASSERT_GE(expected.size(), 40u);
  auto reader = RunProcess(
      {kTests + "/wire_reader", "--timeout", "60", "--dds", reader_vendor, "--domain", domain},
      90s);
  EXPECT_EQ(reader.exit_code, 0) << reader.err;
  const auto received = ParseLines(reader.out, "received");
  for (const auto& [type, sent] : expected) {
    auto it = received.find(type);
    if (it == received.end()) {
      ADD_FAILURE() << type << ": nothing arrived";
      continue;
    }
    EXPECT_EQ(it->second, sent) << type;
  }
}

TEST(CrossVendorTest, FastDdsWriterToCycloneReaderEveryType) {
  CheckEveryType("fastdds", "cyclonedds", "45");
}

TEST(CrossVendorTest, CycloneWriterToFastDdsReaderEveryType) {
  CheckEveryType("cyclonedds", "fastdds", "46");
}

}  // namespace

// The last line of a program's output that holds a JSON object (dds_peer and the tools print
// their summary so), parsed; an empty object when there is none or it does not parse, so a
// test's comparison fails with what the program printed instead of an exception.
#ifndef SAVIOUR_TESTS_SUPPORT_JSON_LINES_H_
#define SAVIOUR_TESTS_SUPPORT_JSON_LINES_H_

#include <nlohmann/json.hpp>
#include <string>

namespace saviour::testing {

inline nlohmann::json LastJsonLine(const std::string& out) {
  const size_t start = out.rfind("\n{");
  const size_t at = start == std::string::npos ? out.find('{') : start + 1;
  if (at == std::string::npos) return nlohmann::json::object();
  const std::string line = out.substr(at, out.find('\n', at) - at);
  nlohmann::json parsed = nlohmann::json::parse(line, nullptr, false);
  return parsed.is_discarded() ? nlohmann::json::object() : parsed;
}

}  // namespace saviour::testing

#endif  // SAVIOUR_TESTS_SUPPORT_JSON_LINES_H_

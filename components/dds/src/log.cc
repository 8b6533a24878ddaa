#include "saviour/dds/log.h"

#include <strings.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace saviour {

std::optional<LogLevel> ParseLogLevel(const std::string& text) {
  static const struct {
    const char* name;
    LogLevel level;
  } kLevels[] = {{"debug", LogLevel::kDebug},
                 {"info", LogLevel::kInfo},
                 {"warn", LogLevel::kWarn},
                 {"warning", LogLevel::kWarn},
                 {"error", LogLevel::kError}};
  for (const auto& l : kLevels) {
    if (strcasecmp(text.c_str(), l.name) == 0) return l.level;
  }
  return std::nullopt;
}

LogLevel Logger::DefaultLevel() {
  const char* env = std::getenv("SAVIOUR_LOG_LEVEL");
  if (env == nullptr) return LogLevel::kInfo;
  return ParseLogLevel(env).value_or(LogLevel::kInfo);
}

void Logger::Write(LogLevel level, const std::string& message) const {
  static const char* const kNames[] = {"DEBUG", "INFO", "WARN", "ERROR"};
  const double now =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  const std::string line =
      fmt::format("[{}] [{:.6f}] [{}]: {}\n", kNames[static_cast<int>(level)], now, name_, message);
  std::fwrite(line.data(), 1, line.size(), stderr);
}

}  // namespace saviour

// Logger: levelled log lines tagged with the node's name, on stderr:
//   [WARN] [1765640000.123456] [robot1.slam]: skipped a scan with 3 NaN ranges
// Thread-safe: each line is written with one call.
#ifndef SAVIOUR_DDS_LOG_H_
#define SAVIOUR_DDS_LOG_H_

#include <fmt/format.h>

#include <optional>
#include <string>

namespace saviour {

enum class LogLevel { kDebug = 0, kInfo = 1, kWarn = 2, kError = 3 };

// "debug" | "info" | "warn" | "error" (case-insensitive); nullopt otherwise.
std::optional<LogLevel> ParseLogLevel(const std::string& text);

class Logger {
 public:
  explicit Logger(std::string name, LogLevel level = DefaultLevel())
      : name_(std::move(name)), level_(level) {}

  // The level from $SAVIOUR_LOG_LEVEL, else info.
  static LogLevel DefaultLevel();

  void set_level(LogLevel level) { level_ = level; }
  LogLevel level() const { return level_; }
  const std::string& name() const { return name_; }

  template <class... Args>
  void Debug(fmt::format_string<Args...> f, Args&&... args) const {
    Log(LogLevel::kDebug, f, std::forward<Args>(args)...);
  }
  template <class... Args>
  void Info(fmt::format_string<Args...> f, Args&&... args) const {
    Log(LogLevel::kInfo, f, std::forward<Args>(args)...);
  }
  template <class... Args>
  void Warn(fmt::format_string<Args...> f, Args&&... args) const {
    Log(LogLevel::kWarn, f, std::forward<Args>(args)...);
  }
  template <class... Args>
  void Error(fmt::format_string<Args...> f, Args&&... args) const {
    Log(LogLevel::kError, f, std::forward<Args>(args)...);
  }

 private:
  template <class... Args>
  void Log(LogLevel level, fmt::format_string<Args...> f, Args&&... args) const {
    if (level < level_) return;
    Write(level, fmt::format(f, std::forward<Args>(args)...));
  }
  void Write(LogLevel level, const std::string& message) const;

  std::string name_;
  LogLevel level_;
};

}  // namespace saviour

#endif  // SAVIOUR_DDS_LOG_H_

// Subprocess: runs a program with a timeout and captures its output, for tests that drive
// real processes. A process still running when its Subprocess is destroyed gets SIGTERM,
// then SIGKILL, so a failing test never leaves processes behind. Not thread-safe.
#ifndef SAVIOUR_TESTS_SUPPORT_SUBPROCESS_H_
#define SAVIOUR_TESTS_SUPPORT_SUBPROCESS_H_

#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

namespace saviour::testing {

class Subprocess {
 public:
  // Starts argv[0] (a path) with the arguments; stdout and stderr are captured separately.
  explicit Subprocess(std::vector<std::string> argv);
  ~Subprocess();
  Subprocess(const Subprocess&) = delete;
  Subprocess& operator=(const Subprocess&) = delete;

  // Waits for exit; returns the exit code, 128+signal if killed, or -1 on timeout (the
  // process is then killed).
  int Wait(std::chrono::milliseconds timeout);
  // Waits until stdout (stderr) contains `text`; false on timeout or exit.
  bool WaitForOutput(const std::string& text, std::chrono::milliseconds timeout) {
    return WaitFor(out_, text, timeout);
  }
  bool WaitForErrorOutput(const std::string& text, std::chrono::milliseconds timeout) {
    return WaitFor(err_, text, timeout);
  }
  // Sends a signal.
  void Signal(int signal);

  const std::string& out() const { return out_; }
  const std::string& err() const { return err_; }
  pid_t pid() const { return pid_; }

 private:
  // Reads what is available, waiting at most `timeout`; false once both pipes closed.
  bool Pump(std::chrono::milliseconds timeout);
  bool WaitFor(const std::string& stream, const std::string& text,
               std::chrono::milliseconds timeout);
  pid_t pid_ = -1;
  int out_fd_ = -1, err_fd_ = -1;
  std::string out_, err_;
  bool exited_ = false;
  int status_ = 0;
};

// A convenience: runs to completion.
struct ProcessResult {
  int exit_code;
  std::string out, err;
};
ProcessResult RunProcess(std::vector<std::string> argv, std::chrono::milliseconds timeout);

}  // namespace saviour::testing

#endif  // SAVIOUR_TESTS_SUPPORT_SUBPROCESS_H_

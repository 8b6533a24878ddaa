#include "subprocess.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>

namespace saviour::testing {

using Clock = std::chrono::steady_clock;

Subprocess::Subprocess(std::vector<std::string> argv) {
  int out_pipe[2], err_pipe[2];
  if (pipe(out_pipe) != 0 || pipe(err_pipe) != 0) return;
  pid_ = fork();
  if (pid_ == 0) {
    setpgid(0, 0);  // its own group: killing it takes its children too
    dup2(out_pipe[1], 1);
    dup2(err_pipe[1], 2);
    close(out_pipe[0]);
    close(err_pipe[0]);
    std::vector<char*> args;
    for (auto& a : argv) args.push_back(a.data());
    args.push_back(nullptr);
    execv(args[0], args.data());
    std::fprintf(stderr, "exec %s: %s\n", args[0], std::strerror(errno));
    _exit(127);
  }
  close(out_pipe[1]);
  close(err_pipe[1]);
  out_fd_ = out_pipe[0];
  err_fd_ = err_pipe[0];
  fcntl(out_fd_, F_SETFL, O_NONBLOCK);
  fcntl(err_fd_, F_SETFL, O_NONBLOCK);
}

Subprocess::~Subprocess() {
  if (pid_ > 0 && !exited_) {
    kill(-pid_, SIGTERM);
    if (Wait(std::chrono::milliseconds(3000)) == -1) {
      kill(-pid_, SIGKILL);
      waitpid(pid_, &status_, 0);
    }
  }
  if (out_fd_ >= 0) close(out_fd_);
  if (err_fd_ >= 0) close(err_fd_);
}

bool Subprocess::Pump(std::chrono::milliseconds timeout) {
  pollfd fds[2] = {{out_fd_, POLLIN, 0}, {err_fd_, POLLIN, 0}};
  const int open_fds = (out_fd_ >= 0) + (err_fd_ >= 0);
  if (open_fds == 0) return false;
  poll(fds, 2, static_cast<int>(timeout.count()));
  char buffer[65536];
  for (int i = 0; i < 2; ++i) {
    int& fd = i == 0 ? out_fd_ : err_fd_;
    if (fd < 0) continue;
    while (true) {
      const ssize_t n = read(fd, buffer, sizeof(buffer));
      if (n > 0) {
        (i == 0 ? out_ : err_).append(buffer, n);
        continue;
      }
      if (n == 0) {
        close(fd);
        fd = -1;
      }
      break;
    }
  }
  return out_fd_ >= 0 || err_fd_ >= 0;
}

int Subprocess::Wait(std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (!exited_) {
    Pump(std::chrono::milliseconds(10));
    if (waitpid(pid_, &status_, WNOHANG) == pid_) {
      exited_ = true;
      break;
    }
    if (Clock::now() >= deadline) {
      kill(-pid_, SIGKILL);
      waitpid(pid_, &status_, 0);
      exited_ = true;
      while (Pump(std::chrono::milliseconds(10))) {
      }
      return -1;
    }
  }
  while (Pump(std::chrono::milliseconds(10))) {
  }
  if (WIFEXITED(status_)) return WEXITSTATUS(status_);
  return 128 + WTERMSIG(status_);
}

bool Subprocess::WaitFor(const std::string& stream, const std::string& text,
                         std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (stream.find(text) == std::string::npos) {
    if (Clock::now() >= deadline) return false;
    if (!Pump(std::chrono::milliseconds(10)) && stream.find(text) == std::string::npos) {
      return false;
    }
  }
  return true;
}

void Subprocess::Signal(int signal) {
  if (pid_ > 0 && !exited_) kill(pid_, signal);
}

ProcessResult RunProcess(std::vector<std::string> argv, std::chrono::milliseconds timeout) {
  Subprocess p(std::move(argv));
  const int code = p.Wait(timeout);
  return {code, p.out(), p.err()};
}

}  // namespace saviour::testing

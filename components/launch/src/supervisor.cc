#include "saviour/launch/supervisor.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/signalfd.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <vector>

#include "saviour/launch/network_config.h"

extern char** environ;

namespace saviour::launch {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Colours for name prefixes; bright ones read well on dark and light terminals.
constexpr const char* kColours[] = {"\033[36m", "\033[32m", "\033[33m", "\033[35m",
                                    "\033[34m", "\033[96m", "\033[92m", "\033[93m"};
constexpr const char* kReset = "\033[0m";

void WriteAll(int fd, const std::string& text) {
  size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;  // the terminal went away; nothing better to do
    done += static_cast<size_t>(n);
  }
}

std::string DescribeExit(int status) {
  if (WIFEXITED(status)) return "exited with code " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return std::string("killed by signal ") + strsignal(WTERMSIG(status));
  return "ended";
}

int ExitCode(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 1;
}

double CpuSeconds(const rusage& usage) {
  return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

std::string Fixed(double value, int decimals) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.*f", decimals, value);
  return text;
}

// "exited with code 0 (cpu 12.3 s, peak memory 45 MB)"
std::string DescribeRun(int status, const rusage& usage) {
  return DescribeExit(status) + " (cpu " + Fixed(CpuSeconds(usage), 1) + " s, peak memory " +
         Fixed(static_cast<double>(usage.ru_maxrss) / 1024.0, 0) + " MB)";
}

}  // namespace

class Supervisor::Impl {
 public:
  Impl(LaunchDescription description, SupervisorOptions options)
      : description_(std::move(description)), options_(std::move(options)) {}

  int Run();
  int starts(const std::string& name) const {
    for (const Process& process : processes_) {
      if (process.spec.name == name) return process.starts;
    }
    return 0;
  }

 private:
  enum class State { kNotStarted, kRunning, kRespawnPending, kEnded };
  struct Process {
    ComponentSpec spec;
    std::string colour;
    State state = State::kNotStarted;
    pid_t pid = -1;
    int output_fd = -1;  // read end of the child's stdout+stderr pipe
    std::string partial_line;
    std::ofstream log;
    int starts = 0;
    int last_status = 0;
    Clock::time_point respawn_at;
    // What its runs used, summed over respawns (from wait4).
    Clock::time_point started_at;
    double run_s = 0;
    double cpu_s = 0;
    long peak_rss_kb = 0;
  };

  bool Prepare();
  bool Start(Process* process);
  void HandleOutput(Process* process);
  void EmitLine(Process* process, const std::string& line);
  void Say(const std::string& message);
  void Loop();
  void ReapChildren();
  void OnExit(Process* process, int status, const rusage& usage);
  void WriteUsage() const;
  void BeginShutdown(const std::string& why, int exit_code);
  void EscalateShutdown();
  bool StartPending();
  bool AnyAlive() const;
  std::vector<std::string> Environment(const Process& process) const;
  std::vector<std::string> Arguments(const Process& process) const;
  std::string FilePath(const std::string& name) const { return options_.run_dir + "/" + name; }

  LaunchDescription description_;
  SupervisorOptions options_;
  std::vector<Process> processes_;
  std::vector<Process> on_shutdown_;  // started once every one of processes_ has ended
  HostNetworkConfig network_;
  std::map<std::string, std::string> host_environment_;  // points at the files written
  std::ofstream launch_log_;
  size_t next_to_start_ = 0;
  Clock::time_point waiting_since_ = Clock::now();
  bool stopping_ = false;
  int shutdown_step_ = 0;  // 0 = SIGINT sent, 1 = SIGTERM sent, 2 = SIGKILL sent
  Clock::time_point next_escalation_;
  int exit_code_ = 0;
  int signal_fd_ = -1;
};

Supervisor::Supervisor(LaunchDescription description, SupervisorOptions options)
    : impl_(std::make_unique<Impl>(std::move(description), std::move(options))) {}
Supervisor::~Supervisor() = default;
int Supervisor::Run() { return impl_->Run(); }
int Supervisor::starts(const std::string& component) const { return impl_->starts(component); }

void Supervisor::Impl::Say(const std::string& message) {
  const std::string prefix = options_.color ? std::string("\033[1m[launch]") + kReset : "[launch]";
  WriteAll(options_.output_fd, prefix + " " + message + "\n");
  launch_log_ << message << std::endl;
}

bool Supervisor::Impl::Prepare() {
  launch_log_.open(FilePath("launch.log"), std::ios::app);
  network_ = MakeHostNetworkConfig(description_, options_.host);
  if (!network_.fastdds_profiles_xml.empty()) {
    std::ofstream(FilePath("fastdds_profiles.xml")) << network_.fastdds_profiles_xml;
    host_environment_["FASTRTPS_DEFAULT_PROFILES_FILE"] = FilePath("fastdds_profiles.xml");
  }
  if (!network_.cyclonedds_xml.empty()) {
    std::ofstream(FilePath("cyclonedds.xml")) << network_.cyclonedds_xml;
    host_environment_["CYCLONEDDS_URI"] = "file://" + FilePath("cyclonedds.xml");
  }
  std::vector<ComponentSpec> components;
  if (description_.discovery.mode == DiscoverySpec::Mode::kServer) {
    components.push_back(
        MakeDiscoveryServerComponent(description_, "/usr/bin/fast-discovery-server"));
    if (!network_.fastdds_server_profiles_xml.empty()) {
      const std::string file = FilePath("fastdds_server_profiles.xml");
      std::ofstream(file) << network_.fastdds_server_profiles_xml;
      components.back().environment["FASTRTPS_DEFAULT_PROFILES_FILE"] = file;
    }
  }
  // The launcher's own participants (the TopicWatcher's) discover the way its children do.
  for (const auto& [name, value] : host_environment_) setenv(name.c_str(), value.c_str(), 1);
  for (const ComponentSpec& spec : description_.components) components.push_back(spec);
  size_t colour = 0;
  for (ComponentSpec& spec : components) {
    if (!options_.host.empty() && !spec.host.empty() && spec.host != options_.host) continue;
    Process process;
    process.spec = std::move(spec);
    process.colour = kColours[colour++ % std::size(kColours)];
    // "robot1/slam" -> "robot1.slam.log", "robot1.slam.params.yaml"
    std::string file_stem = process.spec.name;
    std::replace(file_stem.begin(), file_stem.end(), '/', '.');
    if (!process.spec.inline_parameters_yaml.empty()) {
      const std::string file = FilePath(file_stem + ".params.yaml");
      std::ofstream(file) << process.spec.inline_parameters_yaml << "\n";
      process.spec.parameter_files.push_back(file);
    }
    if (process.spec.output != OutputMode::kScreen) {
      process.log.open(FilePath(file_stem + ".log"), std::ios::app);
    }
    (process.spec.on_shutdown ? on_shutdown_ : processes_).push_back(std::move(process));
  }
  if (processes_.empty()) {
    Say("nothing to start" +
        (options_.host.empty() ? std::string() : " on host '" + options_.host + "'"));
    return false;
  }
  for (const Process& process : processes_) {
    if (!process.spec.wait_for.empty() && options_.topic_watcher == nullptr) {
      Say(process.spec.name + ": wait_for needs a topic watcher");
      return false;
    }
  }
  return true;
}

std::vector<std::string> Supervisor::Impl::Environment(const Process& process) const {
  std::map<std::string, std::string> variables;
  for (char** entry = environ; *entry; ++entry) {
    const char* equals = std::strchr(*entry, '=');
    if (equals) variables[std::string(*entry, static_cast<size_t>(equals - *entry))] = equals + 1;
  }
  for (const auto& [name, value] : host_environment_) variables[name] = value;
  const ComponentSpec& spec = process.spec;
  if (!spec.dds.empty()) variables["SAVIOUR_DDS"] = spec.dds;
  if (!spec.qos_file.empty()) variables["SAVIOUR_QOS_FILE"] = spec.qos_file;
  if (spec.domain) variables["SAVIOUR_DOMAIN_ID"] = std::to_string(*spec.domain);
  if (!spec.namespace_.empty()) variables["SAVIOUR_NAMESPACE"] = spec.namespace_;
  variables["SAVIOUR_RUN_DIR"] = options_.run_dir;
  if (!options_.line_buffering_library.empty()) {
    std::string& preload = variables["LD_PRELOAD"];
    preload = preload.empty() ? options_.line_buffering_library
                              : options_.line_buffering_library + ":" + preload;
    variables["_STDBUF_O"] = "L";
  }
  for (const auto& [name, value] : spec.environment) variables[name] = value;
  std::vector<std::string> out;
  for (const auto& [name, value] : variables) out.push_back(name + "=" + value);
  return out;
}

std::vector<std::string> Supervisor::Impl::Arguments(const Process& process) const {
  std::vector<std::string> argv = {process.spec.executable};
  argv.insert(argv.end(), process.spec.arguments.begin(), process.spec.arguments.end());
  for (const std::string& file : process.spec.parameter_files) {
    argv.push_back("--params-file");
    argv.push_back(file);
  }
  return argv;
}

bool Supervisor::Impl::Start(Process* process) {
  int pipe_fds[2];
  if (pipe2(pipe_fds, O_CLOEXEC) != 0) {
    Say(process->spec.name + ": cannot create a pipe: " + std::strerror(errno));
    return false;
  }
  const std::vector<std::string> argv_strings = Arguments(*process);
  const std::vector<std::string> env_strings = Environment(*process);
  std::vector<char*> argv, envp;
  for (const std::string& s : argv_strings) argv.push_back(const_cast<char*>(s.c_str()));
  for (const std::string& s : env_strings) envp.push_back(const_cast<char*>(s.c_str()));
  argv.push_back(nullptr);
  envp.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) {
    Say(process->spec.name + ": fork failed: " + std::strerror(errno));
    close(pipe_fds[0]);
    close(pipe_fds[1]);
    return false;
  }
  if (pid == 0) {
    // Child: only async-signal-safe calls from here to exec.
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(1);
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    dup2(pipe_fds[1], STDOUT_FILENO);
    dup2(pipe_fds[1], STDERR_FILENO);
    const int null_fd = open("/dev/null", O_RDONLY);
    if (null_fd >= 0) dup2(null_fd, STDIN_FILENO);
    execve(argv[0], argv.data(), envp.data());
    const char* reason = std::strerror(errno);  // no allocation: the parent may have threads
    (void)!write(STDERR_FILENO, "exec failed: ", 13);
    (void)!write(STDERR_FILENO, reason, std::strlen(reason));
    (void)!write(STDERR_FILENO, "\n", 1);
    _exit(127);
  }
  setpgid(pid, pid);  // also from here, so signals never race the child's own call
  close(pipe_fds[1]);
  fcntl(pipe_fds[0], F_SETFL, O_NONBLOCK);
  process->pid = pid;
  process->output_fd = pipe_fds[0];
  process->state = State::kRunning;
  process->starts++;
  process->started_at = Clock::now();
  std::string command;
  for (const std::string& s : argv_strings) command += (command.empty() ? "" : " ") + s;
  Say("started " + process->spec.name + " (pid " + std::to_string(pid) + "): " + command);
  return true;
}

void Supervisor::Impl::EmitLine(Process* process, const std::string& line) {
  if (process->spec.output != OutputMode::kLog) {
    const std::string prefix = options_.color
                                   ? process->colour + "[" + process->spec.name + "]" + kReset
                                   : "[" + process->spec.name + "]";
    WriteAll(options_.output_fd, prefix + " " + line + "\n");
  }
  if (process->log.is_open()) process->log << line << '\n';
}

void Supervisor::Impl::HandleOutput(Process* process) {
  char buffer[8192];
  while (true) {
    const ssize_t n = read(process->output_fd, buffer, sizeof(buffer));
    if (n > 0) {
      process->partial_line.append(buffer, static_cast<size_t>(n));
      size_t newline;
      while ((newline = process->partial_line.find('\n')) != std::string::npos) {
        EmitLine(process, process->partial_line.substr(0, newline));
        process->partial_line.erase(0, newline + 1);
      }
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno == EAGAIN) break;
    // End of output: every writer (the child and anything it forked) closed it.
    if (!process->partial_line.empty()) EmitLine(process, process->partial_line);
    process->partial_line.clear();
    close(process->output_fd);
    process->output_fd = -1;
    if (process->log.is_open()) process->log.flush();
    break;
  }
}

void Supervisor::Impl::ReapChildren() {
  int status = 0;
  rusage usage{};
  pid_t pid;
  while ((pid = wait4(-1, &status, WNOHANG, &usage)) > 0) {
    for (Process& process : processes_) {
      if (process.pid == pid && process.state == State::kRunning) OnExit(&process, status, usage);
    }
  }
}

void Supervisor::Impl::OnExit(Process* process, int status, const rusage& usage) {
  // Whatever it (or its group) still had in the pipe belongs to this run.
  if (process->output_fd >= 0) HandleOutput(process);
  const pid_t group = process->pid;
  process->pid = -1;
  process->last_status = status;
  process->run_s += SecondsSince(process->started_at);
  process->cpu_s += CpuSeconds(usage);
  process->peak_rss_kb = std::max(process->peak_rss_kb, usage.ru_maxrss);
  const ComponentSpec& spec = process->spec;
  if (stopping_) {
    process->state = State::kEnded;
    Say(spec.name + " " + DescribeRun(status, usage));
    return;
  }
  // Anything the component left in its process group goes with it.
  kill(-group, SIGKILL);
  if (spec.required) {
    process->state = State::kEnded;
    BeginShutdown("required component " + spec.name + " " + DescribeExit(status), ExitCode(status));
    return;
  }
  const int restarts = process->starts - 1;
  if (spec.respawn && (spec.respawn_max < 0 || restarts < spec.respawn_max)) {
    process->state = State::kRespawnPending;
    process->respawn_at = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(spec.respawn_delay_s));
    Say(spec.name + " " + DescribeExit(status) + "; respawn " + std::to_string(restarts + 1) +
        (spec.respawn_max < 0 ? "" : "/" + std::to_string(spec.respawn_max)) + " in " +
        std::to_string(spec.respawn_delay_s).substr(0, 4) + " s");
    return;
  }
  process->state = State::kEnded;
  Say(spec.name + " " + DescribeRun(status, usage) +
      (spec.respawn ? " (no respawn left: " + std::to_string(restarts) + " done)" : ""));
}

void Supervisor::Impl::BeginShutdown(const std::string& why, int exit_code) {
  if (stopping_) return;
  stopping_ = true;
  exit_code_ = exit_code;
  Say(why + "; stopping (SIGINT, then SIGTERM and SIGKILL " +
      std::to_string(description_.shutdown_timeout_s).substr(0, 4) + " s apart)");
  for (Process& process : processes_) {
    if (process.state == State::kRunning) {
      kill(-process.pid, SIGINT);
    } else if (process.state != State::kEnded) {
      process.state = State::kEnded;
    }
  }
  shutdown_step_ = 0;
  next_escalation_ =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(description_.shutdown_timeout_s));
}

void Supervisor::Impl::EscalateShutdown() {
  if (Clock::now() < next_escalation_ || shutdown_step_ >= 2) return;
  shutdown_step_++;
  const int signal = shutdown_step_ == 1 ? SIGTERM : SIGKILL;
  for (Process& process : processes_) {
    if (process.state != State::kRunning) continue;
    Say(process.spec.name + " still running; sending " +
        (signal == SIGTERM ? "SIGTERM" : "SIGKILL"));
    kill(-process.pid, signal);
  }
  next_escalation_ =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(description_.shutdown_timeout_s));
}

bool Supervisor::Impl::StartPending() {
  // In file order; a component whose wait_for is not met holds back the ones after it.
  while (next_to_start_ < processes_.size() && !stopping_) {
    Process& process = processes_[next_to_start_];
    for (const TopicCondition& condition : process.spec.wait_for) {
      if (options_.topic_watcher->WriterSeen(condition.topic, condition.domain, process.spec.dds)) {
        continue;
      }
      if (SecondsSince(waiting_since_) > condition.timeout_s) {
        BeginShutdown(process.spec.name + ": no writer of " + condition.topic + " in domain " +
                          std::to_string(condition.domain) + " within " +
                          std::to_string(condition.timeout_s).substr(0, 5) + " s",
                      1);
      }
      return true;
    }
    if (!Start(&process)) {
      BeginShutdown("cannot start " + process.spec.name, 1);
      return false;
    }
    ++next_to_start_;
    waiting_since_ = Clock::now();
  }
  for (Process& process : processes_) {
    if (process.state == State::kRespawnPending && Clock::now() >= process.respawn_at &&
        !stopping_) {
      if (!Start(&process)) process.state = State::kEnded;
    }
  }
  return true;
}

bool Supervisor::Impl::AnyAlive() const {
  for (const Process& process : processes_) {
    if (process.state == State::kRunning || process.state == State::kRespawnPending ||
        process.output_fd >= 0) {
      return true;
    }
  }
  return next_to_start_ < processes_.size() && !stopping_;
}

void Supervisor::Impl::WriteUsage() const {
  nlohmann::json components = nlohmann::json::array();
  for (const Process& process : processes_) {
    components.push_back(
        {{"name", process.spec.name},
         {"starts", process.starts},
         {"exit_code", process.starts > 0 ? ExitCode(process.last_status) : -1},
         {"run_s", process.run_s},
         {"cpu_s", process.cpu_s},
         {"cpu_percent", process.run_s > 0 ? 100 * process.cpu_s / process.run_s : 0},
         {"peak_rss_mb", static_cast<double>(process.peak_rss_kb) / 1024.0}});
  }
  std::ofstream(FilePath("components.json"))
      << nlohmann::json{{"components", components}}.dump(2) << "\n";
}

int Supervisor::Impl::Run() {
  if (!Prepare()) return 1;
  sigset_t signals, previous;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGCHLD);
  sigprocmask(SIG_BLOCK, &signals, &previous);
  signal_fd_ = signalfd(-1, &signals, SFD_CLOEXEC | SFD_NONBLOCK);

  Loop();
  WriteUsage();
  if (!on_shutdown_.empty()) {
    // The second phase: the on_shutdown components, with a fresh shutdown state (Ctrl-C now
    // stops them). A failure among them fails a launch that had succeeded.
    const int first_exit_code = exit_code_;
    std::vector<Process> ended = std::move(processes_);
    processes_ = std::move(on_shutdown_);
    next_to_start_ = 0;
    waiting_since_ = Clock::now();
    stopping_ = false;
    shutdown_step_ = 0;
    exit_code_ = 0;
    std::string names;
    for (const Process& process : processes_)
      names += (names.empty() ? "" : ", ") + process.spec.name;
    Say("running the on_shutdown components: " + names);
    Loop();
    exit_code_ = first_exit_code != 0 ? first_exit_code : exit_code_;
    ended.insert(ended.end(), std::make_move_iterator(processes_.begin()),
                 std::make_move_iterator(processes_.end()));
    processes_ = std::move(ended);
  }
  close(signal_fd_);
  sigprocmask(SIG_SETMASK, &previous, nullptr);
  Say("done; logs in " + options_.run_dir);
  return exit_code_;
}

void Supervisor::Impl::Loop() {
  const int signal_fd = signal_fd_;
  StartPending();
  while (AnyAlive()) {
    std::vector<pollfd> fds;
    std::vector<Process*> owners;
    fds.push_back({signal_fd, POLLIN, 0});
    owners.push_back(nullptr);
    for (Process& process : processes_) {
      if (process.output_fd < 0) continue;
      fds.push_back({process.output_fd, POLLIN, 0});
      owners.push_back(&process);
    }
    poll(fds.data(), fds.size(), 100);
    for (size_t i = 1; i < fds.size(); ++i) {
      if (fds[i].revents) HandleOutput(owners[i]);
    }
    if (fds[0].revents & POLLIN) {
      signalfd_siginfo info;
      while (read(signal_fd, &info, sizeof(info)) == sizeof(info)) {
        if (info.ssi_signo == SIGINT || info.ssi_signo == SIGTERM) {
          if (stopping_ && info.ssi_signo == SIGINT) {
            next_escalation_ = Clock::now();  // a second Ctrl-C: escalate now
          }
          BeginShutdown(
              std::string("received ") + (info.ssi_signo == SIGINT ? "SIGINT" : "SIGTERM"), 0);
        }
      }
    }
    ReapChildren();
    if (stopping_) {
      EscalateShutdown();
      // A child killed with SIGKILL whose grandchildren keep the pipe open: stop reading.
      if (shutdown_step_ >= 2 && Clock::now() >= next_escalation_) {
        for (Process& process : processes_) {
          if (process.state != State::kRunning && process.output_fd >= 0) {
            close(process.output_fd);
            process.output_fd = -1;
          }
        }
      }
    } else {
      StartPending();
    }
  }
  ReapChildren();
  if (!stopping_) {
    // Everything ended on its own.
    bool all_zero = true;
    for (const Process& process : processes_) {
      all_zero = all_zero && process.starts > 0 && ExitCode(process.last_status) == 0;
    }
    exit_code_ = all_zero ? 0 : 1;
    Say(std::string("every component has ended") + (all_zero ? "" : " (some with errors)"));
  }
}

}  // namespace saviour::launch

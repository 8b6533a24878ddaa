// saviour-launch (run as `saviour launch`): starts, watches and stops a launch file's
// components on this host.
//
//   saviour launch launch_configs/mission.yaml robots:=3 [--host station] [--run-dir DIR]
//   saviour launch FILE --check      # read and validate only; print what would start

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "dds_topic_watcher.h"
#include "saviour/launch/launch_file.h"
#include "saviour/launch/supervisor.h"
#include "saviour/security/keystore.h"
#include "shared_memory_cleanup.h"

namespace {

namespace fs = std::filesystem;

std::string SelfDirectory() {
  char path[4096];
  const ssize_t n = readlink("/proc/self/exe", path, sizeof(path) - 1);
  if (n <= 0) return ".";
  return fs::path(std::string(path, n)).parent_path().string();
}

std::string DefaultRunDir(const std::string& file, const std::string& host) {
  const char* root = std::getenv("SAVIOUR_RUNS_DIR");
  char stamp[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(stamp, sizeof(stamp), "%Y%m%d-%H%M%S", std::localtime(&now));
  std::string name = std::string(stamp) + "-" + fs::path(file).stem().string();
  if (!host.empty()) name += "-" + host;
  return (fs::path(root ? root : "runs") / name).string();
}

void PrintPlan(const saviour::launch::LaunchDescription& description, const std::string& host) {
  std::cout << "launch file: " << description.file << "\n";
  if (description.security.enabled) {
    std::cout << "  security: keystore " << description.security.keystore
              << (description.security.create ? " (created if missing)" : "") << "\n";
  }
  for (const auto& [name, value] : description.arguments) {
    std::cout << "  argument " << name << " = " << value << "\n";
  }
  for (const auto& component : description.components) {
    if (!host.empty() && !component.host.empty() && component.host != host) continue;
    std::cout << "  " << component.name << (component.host.empty() ? "" : " @" + component.host)
              << ": " << component.executable;
    for (const std::string& argument : component.arguments) std::cout << " " << argument;
    if (component.domain) std::cout << "  [domain " << *component.domain << "]";
    if (!component.dds.empty()) std::cout << "  [" << component.dds << "]";
    if (!component.enclave.empty()) std::cout << "  [enclave " << component.enclave << "]";
    if (component.required) std::cout << "  [required]";
    if (component.respawn) std::cout << "  [respawn]";
    std::cout << "\n";
  }
}

// The enclaves this host's components (and the launcher's own topic watcher) authenticate as:
// made when the launch file says `create: true`, then checked, so an expired or tampered
// identity stops the launch before anything starts, with the reason.
bool PrepareSecurity(const saviour::launch::LaunchDescription& description,
                     const std::string& host) {
  const saviour::launch::SecuritySpec& security = description.security;
  if (!security.enabled) return true;
  namespace sec = saviour::security;
  if (!sec::KeystoreExists(security.keystore)) {
    if (!security.create) {
      std::cerr << "saviour launch: security is on but " << security.keystore
                << " is not a keystore (set 'create: true' under 'security', or run `saviour "
                   "keystore create "
                << security.keystore << "`)\n";
      return false;
    }
    sec::KeystoreOptions options;
    if (!security.policy.empty()) {
      auto policy = sec::SecurityPolicy::LoadFile(security.policy);
      if (!policy.ok()) {
        std::cerr << "saviour launch: " << policy.status().message() << "\n";
        return false;
      }
      std::ifstream in(security.policy);
      std::stringstream text;
      text << in.rdbuf();
      options.policy_yaml = text.str();
      options.policy_origin = security.policy;
    }
    if (saviour::Status s = sec::CreateKeystore(security.keystore, options); !s.ok()) {
      std::cerr << "saviour launch: " << s.message() << "\n";
      return false;
    }
    std::cout << "[launch] created keystore " << security.keystore << std::endl;
  }
  std::vector<std::string> enclaves = {"/launch"};
  for (const auto& component : description.components) {
    if (!host.empty() && !component.host.empty() && component.host != host) continue;
    enclaves.push_back(component.enclave);
  }
  for (const std::string& enclave : enclaves) {
    if (!fs::is_directory(sec::FilesOf(security.keystore, enclave).folder) && security.create) {
      if (saviour::Status s = sec::AddEnclave(security.keystore, enclave, {}); !s.ok()) {
        std::cerr << "saviour launch: " << s.message() << "\n";
        return false;
      }
      std::cout << "[launch] issued enclave " << enclave << std::endl;
    }
    const saviour::Status s = sec::DiagnoseEnclave(security.keystore, enclave, std::time(nullptr));
    if (!s.ok()) {
      std::cerr << "saviour launch: " << s.message() << "\n";
      return false;
    }
  }
  std::set<std::string> vendors;
  for (const auto& component : description.components) {
    vendors.insert(component.dds.empty() ? "default" : component.dds);
  }
  if (vendors.size() > 1) {
    std::cerr << "[launch] warning: security with both Fast DDS and Cyclone DDS components: a "
                 "secured link between the two vendors works only for some pairs of enclaves "
                 "(docs/SECURITY.md, 'Mixed vendors')\n";
  }
  // The launcher's own participants (the wait_for watcher) are team members too.
  setenv("SAVIOUR_KEYSTORE", security.keystore.c_str(), 1);
  setenv("SAVIOUR_ENCLAVE", "/launch", 1);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Start a Saviour launch file: every component as its own process"};
  std::string file, host, run_dir;
  std::vector<std::string> assignments;
  bool check = false;
  app.add_option("file", file, "Launch file (YAML)")->required()->check(CLI::ExistingFile);
  app.add_option("arguments", assignments, "Launch arguments as name:=value");
  app.add_option("--host", host, "Start only this host's components (multi-host launches)");
  app.add_option("--run-dir", run_dir,
                 "Folder for logs and generated files (default runs/TIME-FILE[-HOST], or under "
                 "$SAVIOUR_RUNS_DIR)");
  app.add_flag("--check", check, "Read and validate the file, print the plan, start nothing");
  CLI11_PARSE(app, argc, argv);
  // A closed terminal or pipe must not kill the launcher in the middle of a shutdown.
  std::signal(SIGPIPE, SIG_IGN);

  auto arguments = saviour::launch::ParseArgumentAssignments(assignments);
  if (!arguments.ok()) {
    std::cerr << "saviour launch: " << arguments.status().message() << "\n";
    return 2;
  }
  if (run_dir.empty()) run_dir = DefaultRunDir(file, host);
  run_dir = fs::absolute(run_dir).string();
  saviour::launch::LoadOptions options;
  options.arguments = arguments.value();
  options.executable_dirs = {SelfDirectory()};
  options.run_dir = run_dir;
  auto description = saviour::launch::LoadLaunchFile(file, options);
  if (!description.ok()) {
    std::cerr << "saviour launch: " << description.status().message() << "\n";
    return 2;
  }
  if (!host.empty()) {
    bool known = false;
    for (const auto& spec : description->hosts) known = known || spec.name == host;
    if (!known) {
      std::cerr << "saviour launch: --host " << host << ": not under 'hosts:' in " << file << "\n";
      return 2;
    }
  }
  if (check) {
    PrintPlan(description.value(), host);
    return 0;
  }

  if (!PrepareSecurity(description.value(), host)) return 2;

  std::error_code error;
  fs::create_directories(run_dir, error);
  if (error) {
    std::cerr << "saviour launch: cannot create " << run_dir << ": " << error.message() << "\n";
    return 1;
  }

  auto watcher = std::make_unique<saviour::launch::DdsTopicWatcher>();
  saviour::launch::SupervisorOptions supervisor_options;
  supervisor_options.run_dir = run_dir;
  supervisor_options.host = host;
  supervisor_options.color = isatty(STDOUT_FILENO) && std::getenv("NO_COLOR") == nullptr;
  supervisor_options.topic_watcher = watcher.get();
  if (access("/usr/libexec/coreutils/libstdbuf.so", R_OK) == 0) {
    supervisor_options.line_buffering_library = "/usr/libexec/coreutils/libstdbuf.so";
  }
  saviour::launch::Supervisor supervisor(std::move(description).value(), supervisor_options);
  const int exit_code = supervisor.Run();
  // The watcher's own participants map shared memory too: gone before the clean-up looks.
  watcher.reset();
  saviour::launch::CleanStaleFastDdsSharedMemory();
  return exit_code;
}

// Reads a YAML launch file (format in docs/LAUNCH.md) into a LaunchDescription: includes
// followed, arguments bound, substitutions expanded, the robot template repeated, every
// component checked (executable found, names unique, values typed) before anything starts.
// Errors carry "file:line:column: what is wrong".
#ifndef SAVIOUR_LAUNCH_LAUNCH_FILE_H_
#define SAVIOUR_LAUNCH_LAUNCH_FILE_H_

#include <map>
#include <string>
#include <vector>

#include "saviour/dds/status.h"
#include "saviour/launch/launch_description.h"

namespace saviour::launch {

struct LoadOptions {
  // name:=value pairs from the command line; they override the file's defaults.
  std::map<std::string, std::string> arguments;
  // Where executables named without a '/' are looked for, in order, before $PATH.
  std::vector<std::string> executable_dirs;
  // Skip the check that executables exist (unit tests of the format).
  bool check_executables = true;
  // The run's folder, for $(run_dir) ("" leaves $(run_dir) an error).
  std::string run_dir;
};

Result<LaunchDescription> LoadLaunchFile(const std::string& path, const LoadOptions& options);

// Parses "name:=value" command-line arguments.
Result<std::map<std::string, std::string>> ParseArgumentAssignments(
    const std::vector<std::string>& assignments);

}  // namespace saviour::launch

#endif  // SAVIOUR_LAUNCH_LAUNCH_FILE_H_

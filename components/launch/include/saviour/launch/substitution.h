// Substitutions in launch files, in the spirit of ROS 2 launch's `$(...)` syntax:
//
//   $(arg NAME)          a launch argument (declared in the file, set by name:=value)
//   $(env NAME)          an environment variable; error when unset
//   $(env NAME DEFAULT)  ... or DEFAULT when unset
//   $(dir)               the directory of the file being read (absolute)
//   $(robot) $(index)    inside the robot template: "robot3" and 3
//   $(word N TEXT)       the N-th (from 1) space-separated word of TEXT, e.g.
//                        $(word 2 $(arg start_$(robot))) with start_robot1:="1.2 14.4 0"
//   $(eval EXPR)         integer arithmetic: + - * / % and parentheses, e.g.
//                        $(eval $(arg domain_base) + $(index))
//
// Substitutions nest (innermost first). "$$" is a literal "$". Pure: no I/O besides getenv.
#ifndef SAVIOUR_LAUNCH_SUBSTITUTION_H_
#define SAVIOUR_LAUNCH_SUBSTITUTION_H_

#include <functional>
#include <map>
#include <optional>
#include <string>

#include "saviour/dds/status.h"

namespace saviour::launch {

struct SubstitutionContext {
  const std::map<std::string, std::string>* arguments = nullptr;
  std::string dir;
  std::optional<std::string> robot;  // set inside the robot template
  std::optional<int> index;
  std::optional<std::string> team;  // "robot1,robot2,..." of the file's `robots: N`
  std::string run_dir;              // the run's folder ($(run_dir)); "" when not launching
  // Environment lookup; defaults to getenv. Tests replace it.
  std::function<std::optional<std::string>(const std::string&)> getenv;
};

// Expands every substitution in `text`. Errors name the offending substitution.
Result<std::string> Substitute(const std::string& text, const SubstitutionContext& context);

// Evaluates an integer expression (the body of $(eval ...)).
Result<long long> EvaluateIntegerExpression(const std::string& expression);

}  // namespace saviour::launch

#endif  // SAVIOUR_LAUNCH_SUBSTITUTION_H_

#include "saviour/dds/type_registry.h"

namespace saviour::dds {

Result<const TypeEntry*> FindType(const std::string& name) {
  const auto& types = GeneratedTypes();
  for (const TypeEntry& t : types) {
    if (t.support->ros_name == name || t.support->dds_name == name) return &t;
  }
  // Suggest types whose last component matches ("Twist" -> geometry_msgs/msg/Twist).
  const std::string base =
      name.substr(name.find_last_of("/:") == std::string::npos ? 0 : name.find_last_of("/:") + 1);
  std::string hint;
  for (const TypeEntry& t : types) {
    const std::string& ros = t.support->ros_name;
    if (!base.empty() && ros.size() >= base.size() &&
        ros.compare(ros.size() - base.size(), base.size(), base) == 0) {
      hint += (hint.empty() ? "" : ", ") + ros;
    }
  }
  return Status::Error(
      "unknown type '" + name + "'" +
      (hint.empty() ? " (see `saviour interface list`)" : "; did you mean " + hint + "?"));
}

}  // namespace saviour::dds

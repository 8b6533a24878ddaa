// SecurityPolicy: which enclave (identity) may publish and subscribe which topics, and how the
// governance protects them — launch_configs/security_policy.yaml, read into plain structs.
// Pure: no DDS, no OpenSSL. Immutable after loading, so safe to share between threads.
#ifndef SAVIOUR_SECURITY_POLICY_H_
#define SAVIOUR_SECURITY_POLICY_H_

#include <string>
#include <vector>

#include "saviour/dds/status.h"

namespace saviour::security {

// OMG DDS Security 1.1 protection kinds, as the governance spells them.
enum class Protection { kNone, kSign, kEncrypt };
const char* ProtectionName(Protection protection);  // "NONE", "SIGN", "ENCRYPT"

struct GovernanceOptions {
  int domain_min = 0;
  int domain_max = 230;  // Cyclone refuses governance with ids above 230
  bool allow_unauthenticated_participants = false;
  bool enable_join_access_control = true;
  Protection rtps = Protection::kSign;
  Protection discovery = Protection::kEncrypt;
  Protection liveliness = Protection::kEncrypt;
  Protection metadata = Protection::kEncrypt;
  Protection data = Protection::kEncrypt;
};

// One enclave's rights, with `<robot>` already substituted. Topics are DDS names (rt/...).
struct Grant {
  std::string enclave;  // "/robot1/navigation"
  std::vector<std::string> publish;
  std::vector<std::string> subscribe;
};

class SecurityPolicy {
 public:
  // Parses policy YAML text; `origin` names it in error messages.
  static Result<SecurityPolicy> Parse(const std::string& yaml, const std::string& origin);
  static Result<SecurityPolicy> LoadFile(const std::string& path);
  // The policy compiled into the programs (launch_configs/security_policy.yaml).
  static const std::string& BuiltInYaml();

  const GovernanceOptions& governance() const { return governance_; }
  // The rights of `enclave`: the exact rule, else the first template (`/<robot>/x`) it matches.
  // An error names the enclaves the policy knows.
  Result<Grant> GrantFor(const std::string& enclave) const;

 private:
  struct Rule {
    std::string pattern;                          // "/<robot>/navigation"
    std::vector<std::string> publish, subscribe;  // ROS names, may hold <robot> and *
  };
  GovernanceOptions governance_;
  std::vector<Rule> rules_;
};

// True iff `name` is a valid enclave name: '/'-separated components of [A-Za-z0-9_], at least
// one, starting with '/' ("/robot1/navigation", "/sim").
bool IsValidEnclaveName(const std::string& name);

// The ROS topic name as a DDS topic name (permissions speak DDS names): "/a/b" -> "rt/a/b";
// "*" stays "*".
std::string DdsTopicName(const std::string& ros_name);

}  // namespace saviour::security

#endif  // SAVIOUR_SECURITY_POLICY_H_

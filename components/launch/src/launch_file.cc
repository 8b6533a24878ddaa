#include "saviour/launch/launch_file.h"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>

#include "saviour/launch/substitution.h"
#include "saviour/security/policy.h"

namespace saviour::launch {

std::string SourceLocation::ToString() const {
  std::string text = file;
  if (line > 0) text += ":" + std::to_string(line) + ":" + std::to_string(column);
  return text;
}

namespace {

namespace fs = std::filesystem;

// The settings a group, an include or the robot template passes down to its components.
struct Scope {
  std::string file;
  std::string dir;
  std::map<std::string, std::string> arguments;
  std::string namespace_;
  std::string host;
  std::string dds;
  std::string qos_file;
  std::map<std::string, std::string> environment;
  OutputMode output = OutputMode::kBoth;
  std::optional<std::string> robot;
  std::optional<int> index;
  std::optional<std::string> team;  // the file's robot ids, comma separated ($(team))
  int include_depth = 0;
};

class Loader {
 public:
  explicit Loader(const LoadOptions& options) : options_(options) {}

  Result<LaunchDescription> Load(const std::string& path) {
    const std::string absolute = fs::absolute(path).lexically_normal().string();
    description_.file = absolute;
    Scope scope;
    Status status = LoadFile(absolute, options_.arguments, /*top_level=*/true, &scope);
    if (!status.ok()) return status;
    if (description_.components.empty()) {
      return Status::Error(absolute + ": no components to launch");
    }
    return std::move(description_);
  }

 private:
  // Reads `path` with `given` argument values into the description, under `parent`'s scope.
  Status LoadFile(const std::string& path, const std::map<std::string, std::string>& given,
                  bool top_level, Scope* parent) {
    YAML::Node root;
    try {
      root = YAML::LoadFile(path);
    } catch (const YAML::BadFile&) {
      return Status::Error(path + ": cannot open launch file");
    } catch (const YAML::Exception& e) {
      return Status::Error(Where(path, e.mark) + ": not valid YAML: " + e.msg);
    }
    if (!root.IsMap()) return Status::Error(path + ": expected a mapping at the top level");

    Scope scope = *parent;
    scope.file = path;
    scope.dir = fs::path(path).parent_path().string();
    Status status = CheckKeys(root, scope,
                              {"arguments", "hosts", "discovery", "security", "shutdown_timeout",
                               "defaults", "components", "robots", "robot_template"});
    if (!status.ok()) return status;
    if (status = BindArguments(root["arguments"], given, top_level, &scope); !status.ok()) {
      return status;
    }
    if (top_level) description_.arguments = scope.arguments;
    if (root["robots"]) {  // known before any component, so $(team) works everywhere
      Result<long long> count = Integer(root["robots"], scope, "robots", 0, 64);
      if (!count.ok()) return count.status();
      std::string team;
      for (long long k = 1; k <= count.value(); ++k) {
        team += (k > 1 ? "," : "") + std::string("robot") + std::to_string(k);
      }
      scope.team = team;
    }
    if (root["hosts"] && (status = ReadHosts(root["hosts"], scope)).ok() == false) return status;
    if (root["discovery"] && !(status = ReadDiscovery(root["discovery"], scope)).ok()) {
      return status;
    }
    if (root["security"] && !(status = ReadSecurity(root["security"], scope)).ok()) {
      return status;
    }
    if (root["shutdown_timeout"]) {
      Result<double> timeout = Number(root["shutdown_timeout"], scope, "shutdown_timeout");
      if (!timeout.ok()) return timeout.status();
      if (timeout.value() <= 0) {
        return Error(root["shutdown_timeout"], scope, "shutdown_timeout must be > 0");
      }
      description_.shutdown_timeout_s = timeout.value();
    }
    if (root["defaults"] &&
        !(status = ApplyScopeSettings(root["defaults"], &scope,
                                      {"namespace", "host", "dds", "qos_file", "env", "output"}))
             .ok()) {
      return status;
    }
    if (root["components"] && !(status = ReadEntries(root["components"], scope)).ok()) {
      return status;
    }
    return ReadRobots(root, scope);
  }

  // --- arguments -------------------------------------------------------------------------

  Status BindArguments(const YAML::Node& declared, const std::map<std::string, std::string>& given,
                       bool top_level, Scope* scope) {
    scope->arguments.clear();
    if (declared && !declared.IsMap()) {
      return Error(declared, *scope, "'arguments' must map names to defaults");
    }
    std::set<std::string> names;
    if (declared) {
      for (const auto& entry : declared) {
        const std::string name = entry.first.Scalar();
        names.insert(name);
        YAML::Node default_value = entry.second;
        if (entry.second.IsMap()) {
          Status status = CheckKeys(entry.second, *scope, {"default", "description"});
          if (!status.ok()) return status;
          default_value = entry.second["default"];
        } else if (entry.second.IsSequence()) {
          return Error(
              entry.second, *scope,
              "argument '" + name + "': expected a default value or {default, description}");
        }
        auto it = given.find(name);
        if (it != given.end()) {
          scope->arguments[name] = it->second;
        } else if (default_value && !default_value.IsNull()) {
          // Defaults may refer to earlier arguments, $(env ...) and $(dir).
          Result<std::string> value = Text(default_value, *scope);
          if (!value.ok()) return value.status();
          scope->arguments[name] = value.value();
        } else {
          return Error(entry.first, *scope,
                       "argument '" + name + "' has no default; pass " + name + ":=VALUE");
        }
      }
    }
    for (const auto& [name, value] : given) {
      if (!names.count(name)) {
        return Status::Error(scope->file + ": unknown argument '" + name + "'" +
                             (top_level ? " on the command line" : " in the include") +
                             (names.empty() ? " (the file declares none)" : ""));
      }
    }
    return Status();
  }

  // --- hosts and discovery -----------------------------------------------------------------

  Status ReadHosts(const YAML::Node& hosts, const Scope& scope) {
    if (!hosts.IsMap()) return Error(hosts, scope, "'hosts' must map host names to settings");
    for (const auto& entry : hosts) {
      HostSpec host;
      host.name = entry.first.Scalar();
      if (entry.second.IsMap()) {
        Status status = CheckKeys(entry.second, scope, {"address"});
        if (!status.ok()) return status;
        if (entry.second["address"]) {
          Result<std::string> address = Text(entry.second["address"], scope);
          if (!address.ok()) return address.status();
          host.address = address.value();
        }
      } else if (!entry.second.IsNull()) {
        return Error(entry.second, scope, "host '" + host.name + "': expected {address: IP}");
      }
      for (const HostSpec& known : description_.hosts) {
        if (known.name == host.name) {
          return Error(entry.first, scope, "host '" + host.name + "' is declared twice");
        }
      }
      description_.hosts.push_back(host);
    }
    return Status();
  }

  Status ReadDiscovery(const YAML::Node& node, const Scope& scope) {
    if (!node.IsMap()) return Error(node, scope, "'discovery' must be a mapping");
    Status status = CheckKeys(
        node, scope,
        {"mode", "peers", "server", "port", "transport", "shm_segment_mb", "shm_port_queue"});
    if (!status.ok()) return status;
    DiscoverySpec& discovery = description_.discovery;
    if (node["mode"]) {
      Result<std::string> mode = Text(node["mode"], scope);
      if (!mode.ok()) return mode.status();
      if (mode.value() == "multicast") {
        discovery.mode = DiscoverySpec::Mode::kMulticast;
      } else if (mode.value() == "static_peers") {
        discovery.mode = DiscoverySpec::Mode::kStaticPeers;
      } else if (mode.value() == "server") {
        discovery.mode = DiscoverySpec::Mode::kServer;
      } else {
        return Error(
            node["mode"], scope,
            "discovery mode '" + mode.value() + "': expected multicast, static_peers or server");
      }
    }
    if (node["peers"]) {
      Result<std::vector<std::string>> peers = TextList(node["peers"], scope, "peers");
      if (!peers.ok()) return peers.status();
      discovery.peers = peers.value();
    }
    if (node["server"]) {
      Result<std::string> server = Text(node["server"], scope);
      if (!server.ok()) return server.status();
      discovery.server_host = server.value();
    }
    if (node["port"]) {
      Result<long long> port = Integer(node["port"], scope, "port", 1, 65535);
      if (!port.ok()) return port.status();
      discovery.server_port = static_cast<int>(port.value());
    }
    if (node["transport"]) {
      Result<std::string> transport = Text(node["transport"], scope);
      if (!transport.ok()) return transport.status();
      if (transport.value() != "udp" && transport.value() != "default") {
        return Error(node["transport"], scope, "transport must be 'udp' or 'default'");
      }
      discovery.udp_only = transport.value() == "udp";
    }
    if (node["shm_segment_mb"]) {
      Result<long long> mb = Integer(node["shm_segment_mb"], scope, "shm_segment_mb", 1, 4096);
      if (!mb.ok()) return mb.status();
      discovery.shm_segment_mb = static_cast<int>(mb.value());
    }
    if (node["shm_port_queue"]) {
      Result<long long> queue =
          Integer(node["shm_port_queue"], scope, "shm_port_queue", 16, 1 << 20);
      if (!queue.ok()) return queue.status();
      discovery.shm_port_queue = static_cast<int>(queue.value());
    }
    if (discovery.udp_only && discovery.SizesSharedMemory()) {
      return Error(node, scope,
                   "shm_segment_mb and shm_port_queue size the shared-memory transport, which "
                   "'transport: udp' leaves out");
    }
    if (discovery.mode == DiscoverySpec::Mode::kServer && discovery.server_host.empty()) {
      return Error(node, scope, "discovery mode 'server' needs 'server: HOST'");
    }
    return Status();
  }

  Status ReadSecurity(const YAML::Node& node, const Scope& scope) {
    if (!node.IsMap()) return Error(node, scope, "'security' must be a mapping with 'keystore'");
    Status status = CheckKeys(node, scope, {"enabled", "keystore", "create", "policy"});
    if (!status.ok()) return status;
    SecuritySpec& security = description_.security;
    security.enabled = true;
    if (node["enabled"]) {
      Result<bool> enabled = Bool(node["enabled"], scope, "enabled");
      if (!enabled.ok()) return enabled.status();
      security.enabled = enabled.value();
    }
    if (!node["keystore"]) return Error(node, scope, "'security' needs 'keystore: DIR'");
    Result<std::string> keystore = Path(node["keystore"], scope);
    if (!keystore.ok()) return keystore.status();
    security.keystore = keystore.value();
    if (node["create"]) {
      Result<bool> create = Bool(node["create"], scope, "create");
      if (!create.ok()) return create.status();
      security.create = create.value();
    }
    if (node["policy"]) {
      Result<std::string> policy = Path(node["policy"], scope);
      if (!policy.ok()) return policy.status();
      security.policy = policy.value();
    }
    return Status();
  }

  // --- components, groups, includes, robots -------------------------------------------------

  Status ReadEntries(const YAML::Node& entries, const Scope& scope) {
    if (!entries.IsSequence()) return Error(entries, scope, "'components' must be a list");
    for (const auto& entry : entries) {
      if (!entry.IsMap()) return Error(entry, scope, "expected a component, group or include");
      Status status;
      if (entry["include"]) {
        status = ReadInclude(entry, scope);
      } else if (entry["group"]) {
        status = ReadGroup(entry, scope);
      } else {
        status = ReadComponent(entry, scope);
      }
      if (!status.ok()) return status;
    }
    return Status();
  }

  Status ReadInclude(const YAML::Node& entry, const Scope& scope) {
    Status status = CheckKeys(entry, scope, {"include", "arguments"});
    if (!status.ok()) return status;
    Result<std::string> file = Path(entry["include"], scope);
    if (!file.ok()) return file.status();
    if (scope.include_depth >= 16) return Error(entry, scope, "includes nested too deeply");
    std::map<std::string, std::string> given;
    if (entry["arguments"]) {
      if (!entry["arguments"].IsMap()) {
        return Error(entry["arguments"], scope, "include 'arguments' must be a mapping");
      }
      for (const auto& argument : entry["arguments"]) {
        Result<std::string> value = Text(argument.second, scope);
        if (!value.ok()) return value.status();
        given[argument.first.Scalar()] = value.value();
      }
    }
    Scope child = scope;
    child.include_depth++;
    child.robot.reset();
    child.index.reset();
    status = LoadFile(file.value(), given, /*top_level=*/false, &child);
    if (!status.ok())
      return Status::Error(status.message() + "\n  included from " + Where(entry, scope));
    return Status();
  }

  Status ReadGroup(const YAML::Node& entry, const Scope& scope) {
    const YAML::Node group = entry["group"];
    if (entry.size() != 1 || !group.IsMap()) {
      return Error(entry, scope, "expected 'group: {namespace, ..., components: [...]}'");
    }
    Scope child = scope;
    Status status = ApplyScopeSettings(
        group, &child, {"namespace", "host", "dds", "qos_file", "env", "output", "components"});
    if (!status.ok()) return status;
    if (!group["components"]) return Error(group, scope, "a group needs 'components'");
    return ReadEntries(group["components"], child);
  }

  Status ReadRobots(const YAML::Node& root, const Scope& scope) {
    const YAML::Node count_node = root["robots"];
    const YAML::Node robot = root["robot_template"];
    if (!count_node && !robot) return Status();
    if (!count_node) return Error(robot, scope, "'robot_template' needs 'robots: N'");
    if (!robot) return Error(count_node, scope, "'robots: N' needs a 'robot_template'");
    Result<long long> count = Integer(count_node, scope, "robots", 0, 64);
    if (!count.ok()) return count.status();
    if (!robot.IsMap()) return Error(robot, scope, "'robot_template' must be a mapping");
    for (int index = 1; index <= count.value(); ++index) {
      Scope child = scope;
      child.index = index;
      child.robot = "robot" + std::to_string(index);
      child.namespace_ = JoinNamespace(scope.namespace_, *child.robot);
      // A robot runs on the host named after it when the launch names one, else on every
      // host; the template's own `host:` overrides either, the file's `defaults` do not.
      child.host = HostKnown(*child.robot) ? *child.robot : "";
      Status status = ApplyScopeSettings(
          robot, &child, {"namespace", "host", "dds", "qos_file", "env", "output", "components"});
      if (!status.ok()) return status;
      if (!robot["components"]) return Error(robot, scope, "'robot_template' needs 'components'");
      if (!(status = ReadEntries(robot["components"], child)).ok()) return status;
    }
    return Status();
  }

  // Settings shared by defaults, groups and the robot template.
  Status ApplyScopeSettings(const YAML::Node& node, Scope* scope,
                            std::initializer_list<const char*> allowed) {
    if (!node.IsMap()) return Error(node, *scope, "expected a mapping");
    Status status = CheckKeys(node, *scope, allowed);
    if (!status.ok()) return status;
    if (node["namespace"]) {
      Result<std::string> ns = Text(node["namespace"], *scope);
      if (!ns.ok()) return ns.status();
      // The robot template's namespace replaces the default "/robotN"; groups nest.
      scope->namespace_ = ns.value().empty() || ns.value()[0] == '/'
                              ? NormalizeNamespace(ns.value())
                              : JoinNamespace(scope->namespace_, ns.value());
    }
    if (node["host"]) {
      Result<std::string> host = Text(node["host"], *scope);
      if (!host.ok()) return host.status();
      scope->host = host.value();
    }
    if (node["dds"]) {
      Result<std::string> dds = Vendor(node["dds"], *scope);
      if (!dds.ok()) return dds.status();
      scope->dds = dds.value();
    }
    if (node["qos_file"]) {
      Result<std::string> file = Path(node["qos_file"], *scope);
      if (!file.ok()) return file.status();
      scope->qos_file = file.value();
    }
    if (node["env"] && !(status = Environment(node["env"], *scope, &scope->environment)).ok()) {
      return status;
    }
    if (node["output"]) {
      Result<OutputMode> output = Output(node["output"], *scope);
      if (!output.ok()) return output.status();
      scope->output = output.value();
    }
    return Status();
  }

  Status ReadComponent(const YAML::Node& node, const Scope& scope) {
    Status status =
        CheckKeys(node, scope,
                  {"name", "executable", "args", "namespace", "domain", "parameters", "env", "dds",
                   "qos_file", "output", "required", "respawn", "respawn_delay", "respawn_max",
                   "host", "wait_for", "enabled", "enclave", "on_shutdown"});
    if (!status.ok()) return status;
    if (node["enabled"]) {  // e.g. enabled: $(arg record): false leaves the component out
      Result<bool> enabled = Bool(node["enabled"], scope, "enabled");
      if (!enabled.ok()) return enabled.status();
      if (!enabled.value()) return Status();
    }
    ComponentSpec component;
    component.location = Location(node, scope);
    component.environment = scope.environment;
    component.dds = scope.dds;
    component.qos_file = scope.qos_file;
    component.output = scope.output;
    component.host = scope.host;
    component.namespace_ = scope.namespace_;

    if (!node["name"]) return Error(node, scope, "a component needs a 'name'");
    Result<std::string> name = Text(node["name"], scope);
    if (!name.ok()) return name.status();
    if (name.value().empty() || name.value().find_first_of(" /\t") != std::string::npos) {
      return Error(node["name"], scope,
                   "component name '" + name.value() + "': expected a word without '/' or spaces");
    }
    if (node["namespace"]) {
      Result<std::string> ns = Text(node["namespace"], scope);
      if (!ns.ok()) return ns.status();
      component.namespace_ = !ns.value().empty() && ns.value()[0] == '/'
                                 ? NormalizeNamespace(ns.value())
                                 : JoinNamespace(scope.namespace_, ns.value());
    }
    component.name = component.namespace_.empty()
                         ? name.value()
                         : component.namespace_.substr(1) + "/" + name.value();
    for (const ComponentSpec& other : description_.components) {
      if (other.name == component.name) {
        return Error(node["name"], scope,
                     "duplicate component name '" + component.name + "' (first at " +
                         other.location.ToString() + ")");
      }
    }

    if (!node["executable"])
      return Error(node, scope, "component '" + component.name + "' needs an 'executable'");
    Result<std::string> executable = Executable(node["executable"], scope);
    if (!executable.ok()) return executable.status();
    component.executable = executable.value();

    if (node["args"]) {
      Result<std::vector<std::string>> arguments = TextList(node["args"], scope, "args");
      if (!arguments.ok()) return arguments.status();
      component.arguments = arguments.value();
    }
    if (node["domain"]) {
      Result<long long> domain = Integer(node["domain"], scope, "domain", 0, 232);
      if (!domain.ok()) return domain.status();
      component.domain = static_cast<int>(domain.value());
    }
    if (node["parameters"] && !(status = Parameters(node["parameters"], scope, &component)).ok()) {
      return status;
    }
    if (node["env"] && !(status = Environment(node["env"], scope, &component.environment)).ok()) {
      return status;
    }
    if (node["dds"]) {
      Result<std::string> dds = Vendor(node["dds"], scope);
      if (!dds.ok()) return dds.status();
      component.dds = dds.value();
    }
    if (node["qos_file"]) {
      Result<std::string> file = Path(node["qos_file"], scope);
      if (!file.ok()) return file.status();
      component.qos_file = file.value();
    }
    if (node["output"]) {
      Result<OutputMode> output = Output(node["output"], scope);
      if (!output.ok()) return output.status();
      component.output = output.value();
    }
    for (auto [key, field] :
         {std::pair{"required", &component.required}, std::pair{"respawn", &component.respawn},
          std::pair{"on_shutdown", &component.on_shutdown}}) {
      if (!node[key]) continue;
      Result<bool> value = Bool(node[key], scope, key);
      if (!value.ok()) return value.status();
      *field = value.value();
    }
    if (component.required && component.respawn) {
      return Error(
          node, scope,
          "component '" + component.name + "': 'required' and 'respawn' exclude each other");
    }
    if (component.on_shutdown && (component.required || component.respawn)) {
      return Error(node, scope,
                   "component '" + component.name +
                       "': an 'on_shutdown' component can be neither 'required' nor 'respawn'");
    }
    if (node["respawn_delay"]) {
      Result<double> delay = Number(node["respawn_delay"], scope, "respawn_delay");
      if (!delay.ok()) return delay.status();
      if (delay.value() < 0) return Error(node["respawn_delay"], scope, "respawn_delay < 0");
      component.respawn_delay_s = delay.value();
    }
    if (node["respawn_max"]) {
      Result<long long> max = Integer(node["respawn_max"], scope, "respawn_max", -1, 1000000);
      if (!max.ok()) return max.status();
      component.respawn_max = static_cast<int>(max.value());
    }
    if (node["host"]) {
      Result<std::string> host = Text(node["host"], scope);
      if (!host.ok()) return host.status();
      component.host = host.value();
    }
    if (!component.host.empty() && !description_.hosts.empty() && !HostKnown(component.host)) {
      return Error(node["host"] ? node["host"] : node, scope,
                   "component '" + component.name + "': host '" + component.host +
                       "' is not under 'hosts:'");
    }
    if (node["wait_for"] && !(status = WaitFor(node["wait_for"], scope, &component)).ok()) {
      return status;
    }
    if (node["enclave"]) {
      Result<std::string> enclave = Text(node["enclave"], scope);
      if (!enclave.ok()) return enclave.status();
      if (!security::IsValidEnclaveName(enclave.value())) {
        return Error(node["enclave"], scope,
                     "enclave '" + enclave.value() + "': expected a name like /robot1/slam");
      }
      component.enclave = enclave.value();
    }
    description_.components.push_back(std::move(component));
    return Status();
  }

  Status Parameters(const YAML::Node& node, const Scope& scope, ComponentSpec* component) {
    // A file, a mapping, or a list of both (ROS 2 style).
    std::vector<YAML::Node> items;
    if (node.IsSequence()) {
      for (const auto& item : node) items.push_back(item);
    } else {
      items.push_back(node);
    }
    YAML::Node inline_parameters(YAML::NodeType::Map);
    for (const YAML::Node& item : items) {
      if (item.IsScalar()) {
        Result<std::string> file = Path(item, scope);
        if (!file.ok()) return file.status();
        if (!fs::exists(file.value())) {
          return Error(item, scope, "parameter file '" + file.value() + "' does not exist");
        }
        component->parameter_files.push_back(file.value());
      } else if (item.IsMap()) {
        for (const auto& entry : item) {
          Result<YAML::Node> value = SubstituteTree(entry.second, scope);
          if (!value.ok()) return value.status();
          inline_parameters[entry.first.Scalar()] = value.value();
        }
      } else {
        return Error(item, scope, "parameters: expected a file name or a mapping");
      }
    }
    if (inline_parameters.size() > 0) {
      YAML::Node document;
      document["/**"]["ros__parameters"] = inline_parameters;
      YAML::Emitter out;
      out << document;
      component->inline_parameters_yaml = out.c_str();
    }
    return Status();
  }

  Status WaitFor(const YAML::Node& node, const Scope& scope, ComponentSpec* component) {
    if (!node.IsSequence())
      return Error(node, scope, "'wait_for' must be a list of {topic, domain}");
    for (const auto& item : node) {
      if (!item.IsMap()) return Error(item, scope, "expected {topic: NAME, domain: N}");
      Status status = CheckKeys(item, scope, {"topic", "domain", "timeout"});
      if (!status.ok()) return status;
      TopicCondition condition;
      if (!item["topic"]) return Error(item, scope, "wait_for needs a 'topic'");
      Result<std::string> topic = Text(item["topic"], scope);
      if (!topic.ok()) return topic.status();
      if (topic.value().empty() || topic.value()[0] != '/') {
        return Error(item["topic"], scope, "wait_for topic must be absolute, e.g. /clock");
      }
      condition.topic = topic.value();
      if (item["domain"]) {
        Result<long long> domain = Integer(item["domain"], scope, "domain", 0, 232);
        if (!domain.ok()) return domain.status();
        condition.domain = static_cast<int>(domain.value());
      } else if (component->domain) {
        condition.domain = *component->domain;
      }
      if (item["timeout"]) {
        Result<double> timeout = Number(item["timeout"], scope, "timeout");
        if (!timeout.ok()) return timeout.status();
        condition.timeout_s = timeout.value();
      }
      component->wait_for.push_back(condition);
    }
    return Status();
  }

  // --- typed values --------------------------------------------------------------------------

  Result<std::string> Text(const YAML::Node& node, const Scope& scope) {
    if (!node.IsScalar()) return Error(node, scope, "expected a single value");
    SubstitutionContext context;
    context.arguments = &scope.arguments;
    context.dir = scope.dir;
    context.robot = scope.robot;
    context.index = scope.index;
    context.team = scope.team;
    context.run_dir = options_.run_dir;
    Result<std::string> text = Substitute(node.Scalar(), context);
    if (!text.ok()) return Error(node, scope, text.status().message());
    return text;
  }

  Result<std::vector<std::string>> TextList(const YAML::Node& node, const Scope& scope,
                                            const std::string& what) {
    if (!node.IsSequence()) return Error(node, scope, "'" + what + "' must be a list");
    std::vector<std::string> values;
    for (const auto& item : node) {
      Result<std::string> value = Text(item, scope);
      if (!value.ok()) return value.status();
      values.push_back(value.value());
    }
    return values;
  }

  Result<YAML::Node> SubstituteTree(const YAML::Node& node, const Scope& scope) {
    if (node.IsScalar()) {
      Result<std::string> text = Text(node, scope);
      if (!text.ok()) return text.status();
      // Keep the value's YAML type (a number stays a number).
      return YAML::Load(text.value().empty() ? "''" : text.value());
    }
    if (node.IsSequence()) {
      YAML::Node out(YAML::NodeType::Sequence);
      for (const auto& item : node) {
        Result<YAML::Node> value = SubstituteTree(item, scope);
        if (!value.ok()) return value;
        out.push_back(value.value());
      }
      return out;
    }
    if (node.IsMap()) {
      YAML::Node out(YAML::NodeType::Map);
      for (const auto& entry : node) {
        Result<YAML::Node> value = SubstituteTree(entry.second, scope);
        if (!value.ok()) return value;
        out[entry.first.Scalar()] = value.value();
      }
      return out;
    }
    return node;
  }

  Result<long long> Integer(const YAML::Node& node, const Scope& scope, const std::string& what,
                            long long min, long long max) {
    Result<std::string> text = Text(node, scope);
    if (!text.ok()) return text.status();
    char* end = nullptr;
    errno = 0;
    const long long value = std::strtoll(text.value().c_str(), &end, 10);
    if (text.value().empty() || *end != '\0' || errno != 0) {
      return Error(node, scope, what + " '" + text.value() + "': expected an integer");
    }
    if (value < min || value > max) {
      return Error(node, scope,
                   what + " " + text.value() + " is out of range " + std::to_string(min) + ".." +
                       std::to_string(max));
    }
    return value;
  }

  Result<double> Number(const YAML::Node& node, const Scope& scope, const std::string& what) {
    Result<std::string> text = Text(node, scope);
    if (!text.ok()) return text.status();
    char* end = nullptr;
    const double value = std::strtod(text.value().c_str(), &end);
    if (text.value().empty() || *end != '\0' || !std::isfinite(value)) {
      return Error(node, scope, what + " '" + text.value() + "': expected a number");
    }
    return value;
  }

  Result<bool> Bool(const YAML::Node& node, const Scope& scope, const std::string& what) {
    Result<std::string> text = Text(node, scope);
    if (!text.ok()) return text.status();
    if (text.value() == "true") return true;
    if (text.value() == "false") return false;
    return Error(node, scope, what + " '" + text.value() + "': expected true or false");
  }

  Result<std::string> Vendor(const YAML::Node& node, const Scope& scope) {
    Result<std::string> text = Text(node, scope);
    if (!text.ok()) return text;
    if (text.value() != "fastdds" && text.value() != "cyclonedds") {
      return Error(node, scope, "dds '" + text.value() + "': expected fastdds or cyclonedds");
    }
    return text;
  }

  Result<OutputMode> Output(const YAML::Node& node, const Scope& scope) {
    Result<std::string> text = Text(node, scope);
    if (!text.ok()) return text.status();
    if (text.value() == "screen") return OutputMode::kScreen;
    if (text.value() == "log") return OutputMode::kLog;
    if (text.value() == "both") return OutputMode::kBoth;
    return Error(node, scope, "output '" + text.value() + "': expected screen, log or both");
  }

  // A path relative to the file it is written in.
  Result<std::string> Path(const YAML::Node& node, const Scope& scope) {
    Result<std::string> text = Text(node, scope);
    if (!text.ok()) return text;
    if (text.value().empty()) return Error(node, scope, "expected a file name");
    fs::path path(text.value());
    if (path.is_relative()) path = fs::path(scope.dir) / path;
    return path.lexically_normal().string();
  }

  Result<std::string> Executable(const YAML::Node& node, const Scope& scope) {
    Result<std::string> text = Text(node, scope);
    if (!text.ok()) return text;
    const std::string& name = text.value();
    if (name.empty()) return Error(node, scope, "executable is empty");
    if (!options_.check_executables) return name;
    std::vector<std::string> candidates;
    if (name.find('/') != std::string::npos) {
      fs::path path(name);
      candidates.push_back((path.is_relative() ? fs::path(scope.dir) / path : path).string());
    } else {
      for (const std::string& dir : options_.executable_dirs)
        candidates.push_back(dir + "/" + name);
      if (const char* path = std::getenv("PATH")) {
        std::stringstream dirs(path);
        for (std::string dir; std::getline(dirs, dir, ':');) {
          if (!dir.empty()) candidates.push_back(dir + "/" + name);
        }
      }
    }
    for (const std::string& candidate : candidates) {
      if (access(candidate.c_str(), X_OK) == 0 && fs::is_regular_file(candidate)) {
        return fs::path(candidate).lexically_normal().string();
      }
    }
    return Error(
        node, scope,
        "unknown executable '" + name + "'" +
            (name.find('/') == std::string::npos ? " (not in the build's bin folder nor on PATH)"
                                                 : " (no such executable file)"));
  }

  Status Environment(const YAML::Node& node, const Scope& scope,
                     std::map<std::string, std::string>* environment) {
    if (!node.IsMap()) return Error(node, scope, "'env' must map variable names to values");
    for (const auto& entry : node) {
      Result<std::string> value = Text(entry.second, scope);
      if (!value.ok()) return value.status();
      (*environment)[entry.first.Scalar()] = value.value();
    }
    return Status();
  }

  // --- helpers -------------------------------------------------------------------------------

  bool HostKnown(const std::string& name) const {
    for (const HostSpec& host : description_.hosts) {
      if (host.name == name) return true;
    }
    return false;
  }

  static std::string NormalizeNamespace(const std::string& ns) {
    std::string out;
    std::stringstream parts(ns);
    for (std::string part; std::getline(parts, part, '/');) {
      if (!part.empty()) out += "/" + part;
    }
    return out;
  }
  static std::string JoinNamespace(const std::string& parent, const std::string& child) {
    return NormalizeNamespace(parent + "/" + child);
  }

  Status CheckKeys(const YAML::Node& node, const Scope& scope,
                   std::initializer_list<const char*> allowed) {
    for (const auto& entry : node) {
      const std::string key = entry.first.Scalar();
      bool known = false;
      for (const char* candidate : allowed) known = known || key == candidate;
      if (!known) {
        std::string list;
        for (const char* candidate : allowed)
          list += std::string(list.empty() ? "" : ", ") + candidate;
        return Error(entry.first, scope,
                     "unknown key '" + key + "' (expected one of: " + list + ")");
      }
    }
    return Status();
  }

  static SourceLocation Location(const YAML::Node& node, const Scope& scope) {
    SourceLocation location;
    location.file = scope.file;
    if (node.Mark().line >= 0) {
      location.line = node.Mark().line + 1;
      location.column = node.Mark().column + 1;
    }
    return location;
  }
  static std::string Where(const std::string& file, const YAML::Mark& mark) {
    SourceLocation location{file, mark.line + 1, mark.column + 1};
    return location.ToString();
  }
  static std::string Where(const YAML::Node& node, const Scope& scope) {
    return Location(node, scope).ToString();
  }
  static Status Error(const YAML::Node& node, const Scope& scope, const std::string& what) {
    return Status::Error(Where(node, scope) + ": " + what);
  }

  const LoadOptions& options_;
  LaunchDescription description_;
};

}  // namespace

Result<LaunchDescription> LoadLaunchFile(const std::string& path, const LoadOptions& options) {
  Loader loader(options);
  Result<LaunchDescription> description = loader.Load(path);
  if (!description.ok()) return description;
  // Cross-checks that need the whole file.
  const DiscoverySpec& discovery = description->discovery;
  auto host_known = [&](const std::string& name) {
    for (const HostSpec& host : description->hosts) {
      if (host.name == name) return true;
    }
    return false;
  };
  if (discovery.mode == DiscoverySpec::Mode::kServer) {
    if (!host_known(discovery.server_host)) {
      return Status::Error(description->file + ": discovery server host '" + discovery.server_host +
                           "' is not under 'hosts:'");
    }
    for (const ComponentSpec& component : description->components) {
      if (component.dds == "cyclonedds") {
        return Status::Error(component.location.ToString() + ": component '" + component.name +
                             "' uses cyclonedds, which cannot use the Fast DDS discovery "
                             "server; use discovery mode static_peers");
      }
    }
  }
  // Security: every component authenticates as its enclave (by default its own name,
  // robot1/slam -> /robot1/slam), through the same variables every node reads.
  if (description->security.enabled) {
    for (ComponentSpec& component : description->components) {
      if (component.enclave.empty()) component.enclave = "/" + component.name;
      component.environment["SAVIOUR_KEYSTORE"] = description->security.keystore;
      component.environment["SAVIOUR_ENCLAVE"] = component.enclave;
    }
  }
  if (discovery.mode != DiscoverySpec::Mode::kMulticast) {
    for (const HostSpec& host : description->hosts) {
      if (host.address.empty()) {
        return Status::Error(
            description->file + ": host '" + host.name +
            "' needs an 'address' for discovery mode " +
            (discovery.mode == DiscoverySpec::Mode::kServer ? "server" : "static_peers"));
      }
    }
  }
  return description;
}

Result<std::map<std::string, std::string>> ParseArgumentAssignments(
    const std::vector<std::string>& assignments) {
  std::map<std::string, std::string> arguments;
  for (const std::string& assignment : assignments) {
    const size_t at = assignment.find(":=");
    if (at == std::string::npos || at == 0) {
      return Status::Error("argument '" + assignment + "': expected name:=value");
    }
    arguments[assignment.substr(0, at)] = assignment.substr(at + 2);
  }
  return arguments;
}

}  // namespace saviour::launch

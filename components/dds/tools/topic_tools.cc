#include "topic_tools.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "saviour/dds/names.h"
#include "saviour/dds/node.h"
#include "saviour/dds/type_registry.h"

namespace saviour::tools {
namespace {

using dds::DiscoveredEndpoint;
using std::chrono::duration;
using std::chrono::steady_clock;

// What discovery has seen of each DDS topic; filled on backend threads.
class TopicGraph {
 public:
  void OnEndpoint(const DiscoveredEndpoint& e) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto& endpoints = e.kind == DiscoveredEndpoint::Kind::kWriter ? writers_ : readers_;
    if (e.alive) {
      endpoints[e.guid] = e;
    } else {
      endpoints.erase(e.guid);
    }
  }

  struct TopicInfo {
    std::set<std::string> types;
    int writers = 0, readers = 0;
    bool any_reliable_writer = false, any_transient_local_writer = false;
  };

  std::map<std::string, TopicInfo> Topics() const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::map<std::string, TopicInfo> topics;
    for (const auto& [guid, e] : writers_) {
      auto& t = topics[e.topic_name];
      t.types.insert(e.type_name);
      ++t.writers;
      t.any_reliable_writer |= e.reliable;
      t.any_transient_local_writer |= e.transient_local;
    }
    for (const auto& [guid, e] : readers_) {
      auto& t = topics[e.topic_name];
      t.types.insert(e.type_name);
      ++t.readers;
    }
    return topics;
  }

 private:
  mutable std::mutex mutex_;
  std::map<std::array<uint8_t, 16>, DiscoveredEndpoint> writers_, readers_;
};

struct ToolNode {
  std::unique_ptr<dds::Node> node;
  std::shared_ptr<TopicGraph> graph = std::make_shared<TopicGraph>();
};

Result<ToolNode> MakeNode(const CommonOptions& common, const std::string& role) {
  ToolNode tool;
  dds::NodeOptions options;
  options.name = "saviour_" + role + "_" + std::to_string(getpid());
  options.domain_id = common.domain;
  options.backend = common.backend;
  std::weak_ptr<TopicGraph> graph = tool.graph;
  options.on_discovery = [graph](const DiscoveredEndpoint& e) {
    if (auto g = graph.lock()) g->OnEndpoint(e);
  };
  auto node = dds::Node::Create(std::move(options));
  if (!node.ok()) return node.status();
  tool.node = std::move(node).value();
  return tool;
}

// Reports a failed node or an invalid topic name; returns the exit code (0 when fine) and the
// resolved topic.
int Prepare(const Result<ToolNode>& tool, const std::string& name, std::string* topic) {
  if (!tool.ok()) {
    std::cerr << "error: " << tool.status().message() << "\n";
    return 1;
  }
  auto resolved = dds::ResolveTopicName(name, "/", tool->node->name());
  if (!resolved.ok()) {
    std::cerr << "error: " << resolved.status().message() << "\n";
    return 2;
  }
  *topic = resolved.value();
  return 0;
}

std::string RosTypeName(const std::string& dds_type) {
  auto entry = dds::FindType(dds_type);
  return entry.ok() ? entry.value()->support->ros_name : dds_type;
}

// Waits until a publisher of `dds_topic` is discovered or the deadline passes; returns the
// topic's info (empty types if none was found). Stops early on Ctrl-C.
TopicGraph::TopicInfo WaitForPublisher(dds::Executor& executor, const TopicGraph& graph,
                                       const std::string& dds_topic, double timeout_s) {
  TopicGraph::TopicInfo info;
  const auto limit = timeout_s > 0 ? std::chrono::nanoseconds(static_cast<int64_t>(timeout_s * 1e9))
                                   : std::chrono::nanoseconds(std::chrono::hours(24 * 365));
  executor.SpinUntil(
      [&] {
        auto topics = graph.Topics();
        auto it = topics.find(dds_topic);
        if (it == topics.end() || it->second.writers == 0) return false;
        info = it->second;
        return true;
      },
      limit);
  return info;
}

// Human-readable YAML-like rendering of a sample, as `ros2 topic echo` prints it.
void PrintYaml(const nlohmann::ordered_json& value, int indent, int truncate, std::string* out) {
  const std::string pad(indent, ' ');
  if (value.is_object()) {
    for (const auto& [key, field] : value.items()) {
      if (field.is_object()) {
        *out += pad + key + ":\n";
        PrintYaml(field, indent + 2, truncate, out);
      } else if (field.is_array() && !field.empty() && field[0].is_object()) {
        *out += pad + key + ":\n";
        for (const auto& element : field) {
          std::string inner;
          PrintYaml(element, indent + 2, truncate, &inner);
          inner[indent] = '-';
          *out += inner;
        }
      } else {
        *out += pad + key + ": ";
        PrintYaml(field, 0, truncate, out);
      }
    }
  } else if (value.is_array()) {
    *out += "[";
    const size_t shown = std::min<size_t>(value.size(), truncate);
    for (size_t i = 0; i < shown; ++i) *out += (i ? ", " : "") + value[i].dump();
    if (shown < value.size()) *out += ", ... (" + std::to_string(value.size()) + " in all)";
    *out += "]\n";
  } else if (value.is_string()) {
    *out += "'" + value.get<std::string>() + "'\n";
  } else {
    *out += value.dump() + "\n";
  }
}

std::string Hex(const std::vector<uint8_t>& bytes) {
  static const char kDigits[] = "0123456789abcdef";
  std::string out;
  out.reserve(bytes.size() * 2);
  for (uint8_t b : bytes) {
    out += kDigits[b >> 4];
    out += kDigits[b & 15];
  }
  return out;
}

}  // namespace

int TopicList(const ListOptions& options) {
  auto tool = MakeNode(options.common, "list");
  if (!tool.ok()) {
    std::cerr << "error: " << tool.status().message() << "\n";
    return 1;
  }
  tool->node->executor().SpinUntil(
      [] { return false; }, std::chrono::milliseconds(static_cast<int>(options.wait_s * 1000)));
  for (const auto& [dds_topic, info] : tool->graph->Topics()) {
    const std::string name = dds::RosTopicName(dds_topic);
    if (name.rfind("ros_discovery_info", 0) == 0) continue;
    std::string line = name;
    if (options.show_types || options.verbose) {
      std::string types;
      for (const auto& t : info.types) types += (types.empty() ? "" : ", ") + RosTypeName(t);
      line += " [" + types + "]";
    }
    if (options.verbose) {
      line += " " + std::to_string(info.writers) + " publisher(s), " +
              std::to_string(info.readers) + " subscriber(s)";
    }
    std::cout << line << "\n";
  }
  return 0;
}

int TopicEcho(const EchoOptions& options) {
  auto tool = MakeNode(options.common, "echo");
  std::string topic;
  if (int rc = Prepare(tool, options.topic, &topic); rc != 0) return rc;
  dds::Node& node = *tool->node;
  const std::string dds_topic = dds::DdsTopicName(topic);
  const auto deadline =
      steady_clock::now() + std::chrono::nanoseconds(static_cast<int64_t>(options.timeout_s * 1e9));

  std::string type_name = options.type;
  TopicGraph::TopicInfo info;
  if (type_name.empty() || options.qos.empty()) {
    info = WaitForPublisher(node.executor(), *tool->graph, dds_topic, options.timeout_s);
    if (info.types.empty() && type_name.empty()) {
      std::cerr << "error: no publisher of " << topic << " found in domain "
                << options.common.domain << (options.timeout_s > 0 ? " within the timeout" : "")
                << "; pass --type to subscribe anyway\n";
      return 1;
    }
    if (type_name.empty()) {
      if (info.types.size() > 1) {
        std::cerr << "error: " << topic << " is published with several types; pass --type\n";
        return 1;
      }
      type_name = *info.types.begin();
    }
  }
  auto entry = dds::FindType(type_name);
  if (!entry.ok()) {
    std::cerr << "error: " << topic << ": " << entry.status().message() << "\n";
    return 1;
  }
  const dds::TypeEntry& type = *entry.value();

  // Like `ros2 topic echo`: match what the publishers offer, so a reliable transient-local
  // publisher also hands over its stored samples.
  dds::QosProfile qos;
  if (!options.qos.empty()) {
    auto named = node.qos_profiles().Get(options.qos);
    if (!named.ok()) {
      std::cerr << "error: " << named.status().message() << "\n";
      return 2;
    }
    qos = named.value();
  } else {
    qos.name = "echo (adapted to publishers)";
    qos.reliability = info.any_reliable_writer ? dds::QosProfile::Reliability::kReliable
                                               : dds::QosProfile::Reliability::kBestEffort;
    qos.durability = info.any_transient_local_writer ? dds::QosProfile::Durability::kTransientLocal
                                                     : dds::QosProfile::Durability::kVolatile;
    qos.depth = 100;
  }

  int received = 0;
  int malformed = 0;
  void* sample = type.support->create();
  auto subscription = node.CreateSerializedSubscription(
      topic, *type.support, qos,
      [&](const dds::SerializedSample& serialized, const dds::SampleInfo&) {
        if (options.count && received >= *options.count) return;
        std::string text;
        if (options.raw) {
          text = Hex(serialized.bytes) + "\n";
        } else if (!type.support->deserialize(serialized.bytes.data(), serialized.bytes.size(),
                                              sample)) {
          ++malformed;
          std::cerr << "warning: a malformed " << type.support->ros_name << " sample ("
                    << serialized.bytes.size() << " bytes) was skipped\n";
          return;
        } else if (options.json) {
          text = type.to_json(sample).dump() + "\n";
        } else {
          PrintYaml(type.to_json(sample), 0, options.truncate, &text);
          text += "---\n";
        }
        std::fwrite(text.data(), 1, text.size(), stdout);
        std::fflush(stdout);
        ++received;
      });
  if (!subscription.ok()) {
    type.support->destroy(sample);
    std::cerr << "error: " << subscription.status().message() << "\n";
    return 1;
  }
  // --timeout bounds the whole command, discovery included.
  const auto remaining = options.timeout_s > 0
                             ? deadline - steady_clock::now()
                             : std::chrono::nanoseconds(std::chrono::hours(24 * 365));
  node.executor().SpinUntil(
      [&] { return options.count && received >= *options.count; },
      std::max<std::chrono::nanoseconds>(remaining, std::chrono::nanoseconds(0)));
  subscription.value().reset();
  type.support->destroy(sample);
  if (options.count && received < *options.count) {
    std::cerr << "error: received " << received << " of " << *options.count << " samples\n";
    return 1;
  }
  return 0;
}

int TopicHz(const HzOptions& options) {
  auto tool = MakeNode(options.common, "hz");
  std::string topic;
  if (int rc = Prepare(tool, options.topic, &topic); rc != 0) return rc;
  dds::Node& node = *tool->node;
  auto info =
      WaitForPublisher(node.executor(), *tool->graph, dds::DdsTopicName(topic), options.timeout_s);
  if (info.types.empty()) {
    std::cerr << "error: no publisher of " << topic << " found\n";
    return 1;
  }
  auto entry = dds::FindType(*info.types.begin());
  // Known types key correctly; an unknown one can only match unkeyed publishers.
  const dds::TypeSupport raw =
      entry.ok() ? *entry.value()->support : dds::MakeSerializedTypeSupport(*info.types.begin());
  dds::QosProfile qos;
  qos.name = "hz";
  qos.reliability = info.any_reliable_writer ? dds::QosProfile::Reliability::kReliable
                                             : dds::QosProfile::Reliability::kBestEffort;
  qos.depth = 100;

  std::deque<steady_clock::time_point> arrivals;
  auto subscription = node.CreateSerializedSubscription(
      topic, raw, qos, [&](const dds::SerializedSample&, const dds::SampleInfo&) {
        arrivals.push_back(steady_clock::now());
        while (static_cast<int>(arrivals.size()) > options.window + 1) arrivals.pop_front();
      });
  if (!subscription.ok()) {
    std::cerr << "error: " << subscription.status().message() << "\n";
    return 1;
  }
  int reports = 0;
  auto timer = node.CreateTimer(std::chrono::seconds(1), [&] {
    if (arrivals.size() < 2) {
      std::cout << "no new messages\n" << std::flush;
      return;
    }
    std::vector<double> gaps;
    for (size_t i = 1; i < arrivals.size(); ++i) {
      gaps.push_back(duration<double>(arrivals[i] - arrivals[i - 1]).count());
    }
    double mean = 0;
    for (double g : gaps) mean += g;
    mean /= gaps.size();
    double var = 0;
    for (double g : gaps) var += (g - mean) * (g - mean);
    std::printf("average rate: %.3f\n\tmin: %.3fs max: %.3fs std dev: %.5fs window: %zu\n",
                1.0 / mean, *std::min_element(gaps.begin(), gaps.end()),
                *std::max_element(gaps.begin(), gaps.end()), std::sqrt(var / gaps.size()),
                gaps.size() + 1);
    std::fflush(stdout);
    ++reports;
  });
  node.executor().SpinUntil([&] { return options.reports && reports >= *options.reports; },
                            std::chrono::hours(24 * 365));
  return 0;
}

int TopicPub(const PubOptions& options) {
  auto entry = dds::FindType(options.type);
  if (!entry.ok()) {
    std::cerr << "error: " << entry.status().message() << "\n";
    return 2;
  }
  const dds::TypeEntry& type = *entry.value();
  YAML::Node yaml;
  try {
    yaml = YAML::Load(options.yaml.empty() ? "{}" : options.yaml);
  } catch (const YAML::Exception& e) {
    std::cerr << "error: the message is not valid YAML: " << e.msg << "\n";
    return 2;
  }
  std::unique_ptr<void, void (*)(void*)> sample(type.support->create(), type.support->destroy);
  if (Status s = type.from_yaml(yaml, sample.get()); !s.ok()) {
    std::cerr << "error: " << type.support->ros_name << ": " << s.message() << "\n";
    return 2;
  }
  if (!(options.rate_hz > 0)) {
    std::cerr << "error: --rate must be positive\n";
    return 2;
  }
  auto tool = MakeNode(options.common, "pub");
  if (!tool.ok()) {
    std::cerr << "error: " << tool.status().message() << "\n";
    return 1;
  }
  dds::Node& node = *tool->node;
  auto publisher = node.CreateGenericPublisher(options.topic, *type.support, options.qos);
  if (!publisher.ok()) {
    std::cerr << "error: " << publisher.status().message() << "\n";
    return 1;
  }
  auto& pub = *publisher.value();
  if (options.wait_matched > 0) {
    node.executor().SpinUntil([&] { return pub.MatchedSubscriptions() >= options.wait_matched; },
                              std::chrono::hours(24 * 365));
  }
  std::cout << "publisher: beginning loop\n" << std::flush;
  int published = 0;
  auto publish_once = [&] {
    if (options.count && published >= *options.count) return;
    if (Status s = pub.Publish(sample.get()); !s.ok()) {
      std::cerr << "error: " << s.message() << "\n";
      return;
    }
    ++published;
    std::cout << "publishing #" << published << ": "
              << type.to_json(sample.get()).dump(-1).substr(0, 200) << "\n"
              << std::flush;
  };
  publish_once();
  auto timer = node.CreateTimer(
      std::chrono::nanoseconds(static_cast<int64_t>(1e9 / options.rate_hz)), publish_once);
  node.executor().SpinUntil([&] { return options.count && published >= *options.count; },
                            std::chrono::hours(24 * 365));
  // Reliable samples still in flight go out before the writer is deleted.
  node.executor().SpinUntil([] { return false; }, std::chrono::milliseconds(200));
  return published > 0 || options.count.value_or(1) == 0 ? 0 : 1;
}

int InterfaceList() {
  std::vector<std::string> names;
  for (const auto& t : dds::GeneratedTypes()) names.push_back(t.support->ros_name);
  std::sort(names.begin(), names.end());
  for (const auto& n : names) std::cout << n << "\n";
  return 0;
}

int InterfaceShow(const std::string& type_name) {
  auto entry = dds::FindType(type_name);
  if (!entry.ok()) {
    std::cerr << "error: " << entry.status().message() << "\n";
    return 1;
  }
  std::cout << "// idl/" << entry.value()->idl_path << "\n" << entry.value()->idl_text;
  return 0;
}

}  // namespace saviour::tools

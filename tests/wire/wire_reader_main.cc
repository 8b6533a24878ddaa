// wire_reader: subscribes to /wire/<pkg>/<Type> for every generated type (reliable,
// transient-local, so it gets what wire_fixture published before it joined) and prints one
// line per type as it arrives: {"type": "...", "received": {...}}. Exits 0 once every type
// arrived, 1 at --timeout.
//
//   wire_reader --timeout S [node arguments: --domain D --dds V ...]

#include <iostream>
#include <set>

#include "saviour/dds/generated_types.h"
#include "saviour/dds/node.h"
#include "saviour/dds/reflection.h"

int main(int argc, char** argv) {
  double timeout_s = 30;
  std::vector<const char*> node_args{argv[0]};
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--timeout" && i + 1 < argc) {
      timeout_s = std::stod(argv[++i]);
    } else {
      node_args.push_back(argv[i]);
    }
  }
  saviour::dds::NodeOptions defaults;
  defaults.name = "wire_reader";
  auto options = saviour::dds::ParseNodeArguments(static_cast<int>(node_args.size()),
                                                  node_args.data(), defaults);
  if (!options.ok()) {
    std::cerr << "error: " << options.status().message() << "\n";
    return 2;
  }
  auto node = saviour::dds::Node::Create(std::move(options).value());
  if (!node.ok()) {
    std::cerr << "error: " << node.status().message() << "\n";
    return 1;
  }
  std::vector<std::shared_ptr<saviour::dds::SubscriptionBase>> subscriptions;
  std::set<std::string> missing;
#define SAVIOUR_SUBSCRIBE_ONE(T)                                                                  \
  {                                                                                               \
    const std::string ros = saviour::dds::MessageTraits<T>::kRosName;                             \
    const std::string topic =                                                                     \
        "/wire/" + ros.substr(0, ros.find('/')) + "/" + ros.substr(ros.rfind('/') + 1);           \
    missing.insert(ros);                                                                          \
    auto sub = node.value()->CreateSubscription<T>(                                               \
        topic, "state", [ros, &missing](const T& msg, const saviour::dds::SampleInfo&) {          \
          if (!missing.erase(ros)) return;                                                        \
          nlohmann::ordered_json line = {{"type", ros}, {"received", saviour::dds::ToJson(msg)}}; \
          std::cout << line.dump() << std::endl;                                                  \
        });                                                                                       \
    if (!sub.ok()) {                                                                              \
      std::cerr << "error: " << sub.status().message() << "\n";                                   \
      return 1;                                                                                   \
    }                                                                                             \
    subscriptions.push_back(sub.value());                                                         \
  }
  SAVIOUR_FOR_EACH_MESSAGE_TYPE(SAVIOUR_SUBSCRIBE_ONE)
#undef SAVIOUR_SUBSCRIBE_ONE
  node.value()->executor().SpinUntil(
      [&] { return missing.empty(); },
      std::chrono::milliseconds(static_cast<int64_t>(timeout_s * 1000)));
  for (const auto& type : missing) std::cerr << "missing: " << type << "\n";
  return missing.empty() ? 0 : 1;
}

// wire_fixture: publishes one filled sample of every generated type on /wire/<pkg>/<Type>
// (reliable, transient-local, so late readers get it) and prints one manifest line per type:
//   {"type": "sensor_msgs/msg/LaserScan", "topic": "/wire/sensor_msgs/LaserScan", "expected":
//   {...}}
// then "ready", and stays up until SIGINT/SIGTERM. Used by check_ros2_wire.mjs.
//
//   wire_fixture --domain D

#include <iostream>

#include "saviour/dds/generated_types.h"
#include "saviour/dds/node.h"
#include "saviour/dds/reflection.h"
#include "saviour/dds/testing/sample_filler.h"

int main(int argc, char** argv) {
  saviour::dds::NodeOptions defaults;
  defaults.name = "wire_fixture";
  auto options = saviour::dds::ParseNodeArguments(argc, argv, defaults);
  if (!options.ok()) {
    std::cerr << "error: " << options.status().message() << "\n";
    return 2;
  }
  auto node = saviour::dds::Node::Create(std::move(options).value());
  if (!node.ok()) {
    std::cerr << "error: " << node.status().message() << "\n";
    return 1;
  }
  std::vector<std::shared_ptr<saviour::dds::GenericPublisher>> publishers;
  int seed = 1;
  bool ok = true;
#define SAVIOUR_PUBLISH_ONE(T)                                                          \
  {                                                                                     \
    T sample;                                                                           \
    saviour::dds::testing::SampleFiller(seed).Fill(&sample);                            \
    seed += 1000;                                                                       \
    std::string ros = saviour::dds::MessageTraits<T>::kRosName;                         \
    std::string topic =                                                                 \
        "/wire/" + ros.substr(0, ros.find('/')) + "/" + ros.substr(ros.rfind('/') + 1); \
    auto pub = node.value()->CreatePublisher<T>(topic, "state");                        \
    if (!pub.ok() || !pub.value()->Publish(sample).ok()) {                              \
      std::cerr << "error: cannot publish " << ros << "\n";                             \
      ok = false;                                                                       \
    } else {                                                                            \
      publishers.push_back(pub.value());                                                \
      nlohmann::ordered_json line = {                                                   \
          {"type", ros}, {"topic", topic}, {"expected", saviour::dds::ToJson(sample)}}; \
      std::cout << line.dump() << "\n";                                                 \
    }                                                                                   \
  }
  SAVIOUR_FOR_EACH_MESSAGE_TYPE(SAVIOUR_PUBLISH_ONE)
#undef SAVIOUR_PUBLISH_ONE
  std::cout << "ready" << std::endl;
  node.value()->executor().Spin();
  return ok ? 0 : 1;
}

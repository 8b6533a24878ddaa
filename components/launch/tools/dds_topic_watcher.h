// DdsTopicWatcher: the launcher's `wait_for` on real DDS. One discovery-only participant per
// domain and vendor asked about; it records every live writer's topic.
#ifndef SAVIOUR_LAUNCH_TOOLS_DDS_TOPIC_WATCHER_H_
#define SAVIOUR_LAUNCH_TOOLS_DDS_TOPIC_WATCHER_H_

#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <utility>

#include "saviour/dds/node.h"
#include "saviour/launch/supervisor.h"

namespace saviour::launch {

class DdsTopicWatcher : public TopicWatcher {
 public:
  bool WriterSeen(const std::string& topic, int domain, const std::string& vendor) override;

 private:
  struct Domain {
    std::mutex mutex;
    std::map<std::string, int> live_writers;  // DDS topic name -> count
    std::chrono::steady_clock::time_point joined;
    // Last, so it goes first: its discovery callbacks use the members above.
    std::unique_ptr<dds::Node> node;
  };
  static std::unique_ptr<Domain> Join(int domain_id, const std::string& vendor);
  std::map<std::pair<int, std::string>, std::unique_ptr<Domain>> domains_;  // (domain, vendor)
};

}  // namespace saviour::launch

#endif  // SAVIOUR_LAUNCH_TOOLS_DDS_TOPIC_WATCHER_H_

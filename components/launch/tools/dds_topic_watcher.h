// DdsTopicWatcher: the launcher's `wait_for` on real DDS. One discovery-only participant per
// domain asked about; it records every live writer's topic.
#ifndef SAVIOUR_LAUNCH_TOOLS_DDS_TOPIC_WATCHER_H_
#define SAVIOUR_LAUNCH_TOOLS_DDS_TOPIC_WATCHER_H_

#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>

#include "saviour/dds/node.h"
#include "saviour/launch/supervisor.h"

namespace saviour::launch {

class DdsTopicWatcher : public TopicWatcher {
 public:
  bool WriterSeen(const std::string& topic, int domain) override;

 private:
  struct Domain {
    std::unique_ptr<dds::Node> node;
    std::mutex mutex;
    std::map<std::string, int> live_writers;  // DDS topic name -> count
  };
  std::map<int, std::unique_ptr<Domain>> domains_;
};

}  // namespace saviour::launch

#endif  // SAVIOUR_LAUNCH_TOOLS_DDS_TOPIC_WATCHER_H_

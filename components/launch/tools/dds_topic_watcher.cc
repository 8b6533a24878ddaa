#include "dds_topic_watcher.h"

#include <cstdio>

#include "saviour/dds/names.h"

namespace saviour::launch {

bool DdsTopicWatcher::WriterSeen(const std::string& topic, int domain_id) {
  auto it = domains_.find(domain_id);
  if (it == domains_.end()) {
    auto domain = std::make_unique<Domain>();
    Domain* raw = domain.get();
    dds::NodeOptions options;
    options.name = "saviour_launch";
    options.domain_id = domain_id;
    options.on_discovery = [raw](const dds::DiscoveredEndpoint& endpoint) {
      if (endpoint.kind != dds::DiscoveredEndpoint::Kind::kWriter) return;
      std::lock_guard<std::mutex> lock(raw->mutex);
      raw->live_writers[endpoint.topic_name] += endpoint.alive ? 1 : -1;
    };
    Result<std::unique_ptr<dds::Node>> node = dds::Node::Create(std::move(options));
    if (node.ok()) {
      domain->node = std::move(node).value();
    } else {
      std::fprintf(stderr, "[launch] cannot watch domain %d: %s\n", domain_id,
                   node.status().message().c_str());
    }
    it = domains_.emplace(domain_id, std::move(domain)).first;
  }
  Domain& domain = *it->second;
  std::lock_guard<std::mutex> lock(domain.mutex);
  auto writers = domain.live_writers.find(dds::DdsTopicName(topic));
  return writers != domain.live_writers.end() && writers->second > 0;
}

}  // namespace saviour::launch

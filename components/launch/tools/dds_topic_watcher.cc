#include "dds_topic_watcher.h"

#include <cstdio>

#include "saviour/dds/names.h"

namespace saviour::launch {
namespace {

// A secured participant whose handshake with the writer's participant stalled never sees
// that writer (docs/SECURITY.md, 'Stalled handshakes'); a new participant handshakes afresh.
constexpr std::chrono::seconds kSecuredRejoinAfter(10);

}  // namespace

std::unique_ptr<DdsTopicWatcher::Domain> DdsTopicWatcher::Join(int domain_id,
                                                               const std::string& vendor) {
  auto domain = std::make_unique<Domain>();
  Domain* raw = domain.get();
  dds::NodeOptions options;
  options.name = "saviour_launch";
  options.domain_id = domain_id;
  options.backend = vendor;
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
  domain->joined = std::chrono::steady_clock::now();
  return domain;
}

bool DdsTopicWatcher::WriterSeen(const std::string& topic, int domain_id,
                                 const std::string& vendor) {
  const auto key = std::make_pair(domain_id, vendor);
  auto it = domains_.find(key);
  if (it == domains_.end()) it = domains_.emplace(key, Join(domain_id, vendor)).first;
  {
    Domain& domain = *it->second;
    std::lock_guard<std::mutex> lock(domain.mutex);
    auto writers = domain.live_writers.find(dds::DdsTopicName(topic));
    if (writers != domain.live_writers.end() && writers->second > 0) return true;
  }
  const Domain& domain = *it->second;
  if (domain.node != nullptr && !domain.node->enclave().empty() &&
      std::chrono::steady_clock::now() - domain.joined > kSecuredRejoinAfter) {
    std::fprintf(stderr,
                 "[launch] no writer of %s in domain %d after %lld s: rejoining the domain "
                 "with a fresh participant (a secured handshake may have stalled)\n",
                 topic.c_str(), domain_id, static_cast<long long>(kSecuredRejoinAfter.count()));
    it->second.reset();  // the old participant leaves before the new one joins
    it->second = Join(domain_id, vendor);
  }
  return false;
}

}  // namespace saviour::launch

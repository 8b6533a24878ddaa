// The Saviour-layer counterpart of PlainEndpoint: a Node with a Publisher and a Subscription
// whose callbacks run on an executor thread (or, with on_receive_thread, on Fast DDS's
// receive thread as the plain baseline does); the same QoS as the plain baseline.
#ifndef SAVIOUR_DDS_BENCH_LAYER_ENDPOINT_H_
#define SAVIOUR_DDS_BENCH_LAYER_ENDPOINT_H_

#include <unistd.h>

#include <thread>

#include "saviour/dds/node.h"

namespace saviour::bench {

// The plain baseline's QoS (BenchQos): keep-all 256, or keep-last 16 for the echo's replies.
inline dds::QosProfile BenchProfile(bool keep_last = false) {
  dds::QosProfile qos;
  qos.name = "bench";
  qos.reliability = dds::QosProfile::Reliability::kReliable;
  qos.durability = dds::QosProfile::Durability::kVolatile;
  qos.history =
      keep_last ? dds::QosProfile::History::kKeepLast : dds::QosProfile::History::kKeepAll;
  qos.depth = 16;
  qos.max_samples = 256;
  return qos;
}

template <class Msg>
class LayerEndpoint {
 public:
  LayerEndpoint(int domain, const std::string& out_topic, const std::string& in_topic,
                std::function<void(Msg&)> on_sample, bool on_receive_thread,
                const std::string& backend = "fastdds", bool replies = false,
                const std::string& keystore = "") {
    dds::NodeOptions options;
    options.name = "bench_" + std::to_string(getpid());
    options.domain_id = domain;
    options.backend = backend;
    // Secured variants: the keystore's /bag enclave may publish and subscribe every topic.
    options.keystore = keystore;
    if (!keystore.empty()) options.enclave = "/bag";
    node_ = std::move(dds::Node::Create(options)).value();
    publisher_ = node_->CreatePublisher<Msg>(out_topic, BenchProfile(replies)).value();
    subscription_ = node_
                        ->template CreateSubscription<Msg>(
                            in_topic, BenchProfile(),
                            [on_sample](const Msg& m, const dds::SampleInfo&) {
                              on_sample(const_cast<Msg&>(m));
                            },
                            dds::SubscriptionOptions{on_receive_thread})
                        .value();
    spinner_ = std::thread([this] {
      node_->executor().SpinUntil([this] { return stop_.load(); }, std::chrono::hours(24));
    });
  }
  ~LayerEndpoint() {
    stop_ = true;
    node_->executor().Stop();
    spinner_.join();
  }

  // Retries while the reliable history is full; gives up after ~10 s (a stalled peer).
  bool Write(const Msg& msg) {
    for (int attempt = 0; attempt < 100; ++attempt) {
      if (publisher_->Publish(msg).ok()) return true;
    }
    return false;
  }
  int Matched() {
    return std::min(publisher_->MatchedSubscriptions(), subscription_->MatchedPublications());
  }

 private:
  std::unique_ptr<dds::Node> node_;
  std::shared_ptr<dds::Publisher<Msg>> publisher_;
  std::shared_ptr<dds::Subscription<Msg>> subscription_;
  std::atomic<bool> stop_{false};
  std::thread spinner_;
};

}  // namespace saviour::bench

#endif  // SAVIOUR_DDS_BENCH_LAYER_ENDPOINT_H_

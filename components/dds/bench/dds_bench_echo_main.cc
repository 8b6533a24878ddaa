// dds_bench_echo: the far side of dds_benchmark. Echoes "ping" samples, counts "burst"
// samples and answers a "last" with the burst's count, through the Saviour layer or plain
// Fast DDS (the same code path the benchmark's near side uses).
//
//   dds_bench_echo plain|layer|layer-inline|cyclone[-secure] CASE DOMAIN  (CASE: 0=64B
//   1=scan720 2=64KiB 3=rgb320x240)

#include <cstdlib>
#include <iostream>
#include <thread>

#include "bench_messages.h"
#include "layer_endpoint.h"
#include "plain_fastdds.h"
#include "sensor_msgs/msg/ImagePubSubTypes.h"
#include "sensor_msgs/msg/LaserScanPubSubTypes.h"

namespace {

template <class Endpoint, class Msg>
int Echo(std::function<std::unique_ptr<Endpoint>(std::function<void(Msg&)>)> make) {
  Endpoint* self = nullptr;
  uint32_t count = 0;
  auto endpoint = make([&](Msg& m) {
    const std::string& role = m.header().frame_id();
    if (role == "ping") {
      self->Write(m);
    } else {
      ++count;
      if (role == "last") {
        m.header().stamp().nanosec(count);
        count = 0;
        self->Write(m);
      }
    }
  });
  self = endpoint.get();
  std::cout << "ready" << std::endl;
  // Executor::ShutdownRequested installs Saviour's SIGINT/SIGTERM handling for both sides.
  while (!saviour::dds::Executor::ShutdownRequested()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return 0;
}

template <class Msg, class PubSubType>
int Run(const std::string& impl, int domain) {
  using Plain = saviour::bench::PlainEndpoint<Msg, PubSubType>;
  using Layer = saviour::bench::LayerEndpoint<Msg>;
  if (impl == "plain") {
    return Echo<Plain, Msg>([domain](std::function<void(Msg&)> cb) {
      return std::make_unique<Plain>(domain, "rt/bench/pong", "rt/bench/ping", std::move(cb),
                                     /*replies=*/true);
    });
  }
  // "layer", "layer-inline" (Fast DDS), "cyclone" (the layer on Cyclone DDS); "-secure" adds
  // DDS Security with the keystore in $SAVIOUR_BENCH_KEYSTORE.
  const bool secure = impl.size() > 7 && impl.compare(impl.size() - 7, 7, "-secure") == 0;
  const std::string base = secure ? impl.substr(0, impl.size() - 7) : impl;
  const char* keystore = std::getenv("SAVIOUR_BENCH_KEYSTORE");
  if (secure && keystore == nullptr) {
    std::cerr << "dds_bench_echo: " << impl << " needs SAVIOUR_BENCH_KEYSTORE\n";
    return 2;
  }
  return Echo<Layer, Msg>([=](std::function<void(Msg&)> cb) {
    return std::make_unique<Layer>(domain, "/bench/pong", "/bench/ping", std::move(cb),
                                   base == "layer-inline",
                                   base == "cyclone" ? "cyclonedds" : "fastdds", /*replies=*/true,
                                   secure ? std::string(keystore) : std::string());
  });
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: dds_bench_echo plain|layer|layer-inline|cyclone CASE DOMAIN\n";
    return 2;
  }
  const std::string impl = argv[1];
  const auto c = static_cast<saviour::bench::Case>(std::atoi(argv[2]));
  const int domain = std::atoi(argv[3]);
  if (saviour::bench::IsScan(c)) {
    return Run<sensor_msgs::msg::LaserScan, sensor_msgs::msg::dds_::LaserScan_PubSubType>(impl,
                                                                                          domain);
  }
  return Run<sensor_msgs::msg::Image, sensor_msgs::msg::dds_::Image_PubSubType>(impl, domain);
}

// dds_benchmark: one-way latency and throughput between two processes, through the Saviour
// layer (callbacks on the executor thread, and on the receive thread) and through plain Fast
// DDS code, on the same messages, side by side in one run.
//
//   build/bin/dds_benchmark [--benchmark_filter=...] [--benchmark_format=json]
//
// With SAVIOUR_BENCH_KEYSTORE=DIR (a keystore holding the /bag enclave) the layer and cyclone
// variants also run with DDS Security ("layer-secure", "cyclone-secure"), for its cost.
// SAVIOUR_BENCH_DOMAINS=FIRST-LAST moves the domains off the default 60-200.
//
// Latency: ping-pong with dds_bench_echo; one-way = round trip / 2 (both processes on this
// host). Reported: mean (the benchmark's time) and p50/p99 counters in microseconds.
// Throughput: bursts of reliable samples the echo counts; msgs/s and MB/s counters, and
// `lost` (must be 0).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <mutex>

#include "bench_messages.h"
#include "layer_endpoint.h"
#include "plain_fastdds.h"
#include "sensor_msgs/msg/ImagePubSubTypes.h"
#include "sensor_msgs/msg/LaserScanPubSubTypes.h"
#include "subprocess.h"

namespace saviour::bench {
namespace {

using Clock = std::chrono::steady_clock;

std::string g_echo_path;

// Pongs seen by the near side; written on a DDS or executor thread.
struct PongBox {
  std::mutex mutex;
  std::condition_variable cv;
  int32_t last_sec = -1;
  uint32_t last_count = 0;

  void Put(int32_t sec, uint32_t count) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (sec < last_sec) return;  // a late duplicate of a repeated warm-up ping
      last_sec = sec;
      last_count = count;
    }
    cv.notify_one();
  }
  // Waits for the pong of sample `sec`; false after `timeout`.
  bool Wait(int32_t sec, uint32_t* count = nullptr,
            std::chrono::milliseconds timeout = std::chrono::seconds(5)) {
    std::unique_lock<std::mutex> lock(mutex);
    const bool ok = cv.wait_for(lock, timeout, [&] { return last_sec >= sec; });
    if (count) *count = last_count;
    return ok;
  }
};

template <class Msg>
Msg MakeMessage(Case c) {
  if constexpr (std::is_same_v<Msg, sensor_msgs::msg::LaserScan>) {
    return MakeScan();
  } else {
    return MakeImage(c);
  }
}

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(p * (v.size() - 1) + 0.5))];
}

template <class Endpoint, class Msg>
void RunBench(benchmark::State& state, const std::string& echo_impl, Case c, int domain,
              bool throughput,
              std::function<std::unique_ptr<Endpoint>(std::function<void(Msg&)>)> make) {
  testing::Subprocess echo(
      {g_echo_path, echo_impl, std::to_string(static_cast<int>(c)), std::to_string(domain)});
  if (!echo.WaitForOutput("ready", std::chrono::seconds(10))) {
    state.SkipWithError(("echo did not start: " + echo.err()).c_str());
    return;
  }
  PongBox box;
  auto endpoint =
      make([&box](Msg& m) { box.Put(m.header().stamp().sec(), m.header().stamp().nanosec()); });
  const auto start = Clock::now();
  while (endpoint->Matched() < 1 && Clock::now() - start < std::chrono::seconds(10)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  Msg msg = MakeMessage<Msg>(c);
  const size_t bytes = dds::TypeSupportOf<Msg>().serialized_size(&msg);
  int32_t seq = 0;
  // Warm-up: discovery settles on both sides (a pong written before the echo matched us is
  // lost, so pings are repeated), buffers grow to size.
  for (int i = 0; i < 50; ++i) {
    msg.header().stamp().sec(++seq);
    int attempts = 0;
    do {
      endpoint->Write(msg);
    } while (!box.Wait(seq, nullptr, std::chrono::milliseconds(100)) && ++attempts < 100);
    if (attempts == 100) {
      state.SkipWithError("no pong during warm-up");
      return;
    }
  }
  std::vector<double> one_way_us;
  const int burst = c == Case::k64B       ? 5000
                    : c == Case::kScan720 ? 2000
                    : c == Case::k64KiB   ? 300
                                          : 100;
  int64_t delivered = 0, lost = 0;
  double total_s = 0;
  for (auto _ : state) {
    if (!throughput) {
      msg.header().stamp().sec(++seq);
      const auto t0 = Clock::now();
      endpoint->Write(msg);
      if (!box.Wait(seq)) {
        state.SkipWithError("pong lost");
        return;
      }
      const double rtt = std::chrono::duration<double>(Clock::now() - t0).count();
      state.SetIterationTime(rtt / 2);
      one_way_us.push_back(rtt / 2 * 1e6);
    } else {
      const auto t0 = Clock::now();
      msg.header().frame_id("burst");
      bool written = true;
      for (int i = 0; i < burst - 1 && written; ++i) written = endpoint->Write(msg);
      if (!written) {
        state.SkipWithError("writer stalled (history full for 10 s)");
        return;
      }
      msg.header().frame_id("last");
      msg.header().stamp().sec(++seq);
      endpoint->Write(msg);
      uint32_t count = 0;
      if (!box.Wait(seq, &count)) {
        state.SkipWithError("burst answer lost");
        return;
      }
      msg.header().frame_id("ping");
      const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
      state.SetIterationTime(seconds);
      total_s += seconds;
      delivered += count;
      lost += burst - static_cast<int64_t>(count);
    }
  }
  state.counters["bytes"] = static_cast<double>(bytes);
  if (!throughput) {
    state.counters["p50_us"] = Percentile(one_way_us, 0.5);
    state.counters["p99_us"] = Percentile(one_way_us, 0.99);
  } else {
    state.counters["msgs_per_s"] = delivered / total_s;
    state.counters["MB_per_s"] = delivered * static_cast<double>(bytes) / total_s / 1e6;
    state.counters["lost"] = static_cast<double>(lost);
  }
}

// Each run gets fresh domains, so endpoints of a previous repetition are never matched.
int NextDomain() {
  static int first = 60, last = 200;
  static int next = [] {
    if (const char* range = std::getenv("SAVIOUR_BENCH_DOMAINS")) {
      std::sscanf(range, "%d-%d", &first, &last);
    }
    return first;
  }();
  if (next > last) next = first;
  return next++;
}

template <class Msg, class PubSubType>
void Register(Case c) {
  using Plain = PlainEndpoint<Msg, PubSubType>;
  using Layer = LayerEndpoint<Msg>;
  const int latency_iterations = c == Case::kRgb320x240 ? 300 : c == Case::k64KiB ? 500 : 2000;
  for (bool throughput : {false, true}) {
    // name, near side, far side (the echo): plain Fast DDS, the layer on Fast DDS (callbacks on
    // the executor or the receive thread), the layer on Cyclone, and the two vendors mixed.
    // layer-inline is left out of throughput: a reliable Publish from a receive-thread callback
    // can deadlock once the history is full (the thread that would process the ACKs is the one
    // blocked), which is what a first run of this benchmark did.
    const struct Variant {
      const char* name;
      const char* near_impl;
      const char* echo_impl;
    } kVariants[] = {{"plain", "plain", "plain"},
                     {"layer", "layer", "layer"},
                     {"layer-inline", "layer-inline", "layer-inline"},
                     {"cyclone", "cyclone", "cyclone"},
                     {"fastdds-cyclone", "layer", "cyclone"},
                     {"layer-secure", "layer-secure", "layer-secure"},
                     {"cyclone-secure", "cyclone-secure", "cyclone-secure"}};
    const bool secure_variants = std::getenv("SAVIOUR_BENCH_KEYSTORE") != nullptr;
    for (const Variant& v : kVariants) {
      const bool secure = std::string(v.name).find("-secure") != std::string::npos;
      if (secure && !secure_variants) continue;
      if (throughput && std::string(v.name) == "layer-inline") continue;
      const std::string name =
          std::string(throughput ? "Throughput/" : "Latency/") + CaseName(c) + "/" + v.name;
      const std::string near_impl = v.near_impl, echo_impl = v.echo_impl;
      auto* b = benchmark::RegisterBenchmark(name.c_str(), [=](benchmark::State& state) {
        const int d = NextDomain();
        if (near_impl == "plain") {
          RunBench<Plain, Msg>(
              state, echo_impl, c, d, throughput, [d](std::function<void(Msg&)> cb) {
                return std::make_unique<Plain>(d, "rt/bench/ping", "rt/bench/pong", std::move(cb));
              });
        } else {
          const bool on_receive_thread = near_impl == "layer-inline";
          const bool near_secure = near_impl.find("-secure") != std::string::npos;
          const std::string backend = near_impl.rfind("cyclone", 0) == 0 ? "cyclonedds" : "fastdds";
          const std::string keystore = near_secure ? std::getenv("SAVIOUR_BENCH_KEYSTORE") : "";
          RunBench<Layer, Msg>(
              state, echo_impl, c, d, throughput,
              [d, on_receive_thread, backend, keystore](std::function<void(Msg&)> cb) {
                return std::make_unique<Layer>(d, "/bench/ping", "/bench/pong", std::move(cb),
                                               on_receive_thread, backend, false, keystore);
              });
        }
      });
      b->UseManualTime()
          ->Unit(benchmark::kMicrosecond)
          ->Iterations(throughput ? 5 : latency_iterations);
    }
  }
}

}  // namespace
}  // namespace saviour::bench

int main(int argc, char** argv) {
  using namespace saviour::bench;
  std::string self(argv[0]);
  g_echo_path = self.substr(0, self.rfind('/') + 1) + "dds_bench_echo";
  Register<sensor_msgs::msg::Image, sensor_msgs::msg::dds_::Image_PubSubType>(Case::k64B);
  Register<sensor_msgs::msg::LaserScan, sensor_msgs::msg::dds_::LaserScan_PubSubType>(
      Case::kScan720);
  Register<sensor_msgs::msg::Image, sensor_msgs::msg::dds_::Image_PubSubType>(Case::k64KiB);
  Register<sensor_msgs::msg::Image, sensor_msgs::msg::dds_::Image_PubSubType>(Case::kRgb320x240);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

// bag_benchmark: how fast `saviour bag record` records 16 robots' traffic, side by side with
// the raw write speed of the same disk measured in the same run, and how precisely
// `saviour bag play` keeps the recorded timing. Prints a Markdown table (docs/PERFORMANCE.md).
//
//   bag_benchmark [--seconds S] [--scales 1,4,8] [--dir DIR] [--domain D] [--compression zstd]
//                 [--keep 1]   (leave the recordings in DIR, e.g. for saviour bag info)
//
// Traffic per robot at scale 1 (docs/TOPICS.md rates): scan 10 Hz (181 rays), odom 20 Hz,
// camera image 5 Hz (320x240 rgb8, 230 KB), compressed image 1 Hz (20 KB), battery 1 Hz,
// pose 10 Hz. Scale k multiplies every rate. Images carry a textured, slowly changing pattern
// with sensor noise, so they compress about as a camera's do (not all zeros, not white noise).
// The publisher runs in this process; the recorder is the real `saviour bag record` process.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "saviour/bag/mcap.h"
#include "saviour/dds/generated_types.h"
#include "saviour/dds/node.h"
#include "subprocess.h"

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using saviour::testing::RunProcess;
using saviour::testing::Subprocess;

const std::string kSaviour = std::string(SAVIOUR_BIN_DIR) + "/saviour";
constexpr int kRobots = 16;

struct Stream {
  std::string topic;
  double rate_hz;
  std::shared_ptr<saviour::dds::GenericPublisher> publisher;
  const void* sample;
  size_t bytes;                  // serialised size
  std::vector<uint8_t> payload;  // the serialised sample
};

struct Traffic {
  std::vector<sensor_msgs::msg::LaserScan> scans;
  std::vector<nav_msgs::msg::Odometry> odoms;
  std::vector<sensor_msgs::msg::Image> images;
  std::vector<sensor_msgs::msg::CompressedImage> compressed;
  std::vector<sensor_msgs::msg::BatteryState> batteries;
  std::vector<geometry_msgs::msg::PoseStamped> poses;
};

void TexturedImage(int robot, sensor_msgs::msg::Image* image) {
  image->width(320);
  image->height(240);
  image->step(960);
  image->encoding("rgb8");
  image->header().frame_id("robot" + std::to_string(robot) + "/camera");
  std::vector<uint8_t> data(320 * 240 * 3);
  std::mt19937 rng(42 + robot);
  for (int y = 0; y < 240; ++y) {
    for (int x = 0; x < 320; ++x) {
      const int noise = static_cast<int>(rng() % 7) - 3;
      const int base = ((x / 20 + y / 20 + robot) % 2) ? 180 : 60;
      for (int c = 0; c < 3; ++c) {
        data[(y * 320 + x) * 3 + c] =
            static_cast<uint8_t>(std::clamp(base + c * 20 + (x + y) / 8 + noise, 0, 255));
      }
    }
  }
  image->data(std::move(data));
}

size_t Serialised(const saviour::dds::TypeSupport& support, const void* sample) {
  return support.serialized_size(sample);
}

// fwrite + fdatasync of `bytes` bytes in 4 MiB blocks: what the disk takes, MB/s.
double RawDiskMBps(const std::string& dir, uint64_t bytes) {
  const std::string path = dir + "/bag_benchmark_raw.bin";
  std::vector<char> block(4 << 20);
  std::mt19937 rng(7);
  for (auto& b : block) b = static_cast<char>(rng());
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return 0;
  const auto start = Clock::now();
  uint64_t done = 0;
  while (done < bytes) {
    const size_t n = static_cast<size_t>(std::min<uint64_t>(block.size(), bytes - done));
    if (std::fwrite(block.data(), 1, n, f) != n) break;
    done += n;
  }
  std::fflush(f);
  ::fdatasync(fileno(f));
  std::fclose(f);
  const double s = std::chrono::duration<double>(Clock::now() - start).count();
  std::remove(path.c_str());
  return done / s / 1e6;
}

struct Run {
  double scale;
  std::string compression;
  uint64_t published = 0, published_bytes = 0;
  double publish_s = 0;
  uint64_t recorded = 0, dropped = 0, lost = 0;
  double file_mb = 0;
  double raw_disk_mbps = 0;
  std::string file;
};

Run RecordOnce(saviour::dds::Node& node, std::vector<Stream>& streams, double scale, double seconds,
               const std::string& compression, const std::string& dir, int domain, int index) {
  Run run;
  run.scale = scale;
  run.compression = compression;
  run.file =
      dir + "/bag_benchmark_" + std::to_string(getpid()) + "_" + std::to_string(index) + ".mcap";
  Subprocess record({kSaviour, "bag", "record", "-o", run.file, "--domain", std::to_string(domain),
                     "--all", "--compression", compression, "-q"});
  // Wait until the recorder subscribed to every stream (it prints one line per topic).
  const auto deadline = Clock::now() + 60s;
  while (Clock::now() < deadline) {
    int n = 0;
    for (size_t p = record.out().find("recording "); p != std::string::npos;
         p = record.out().find("recording ", p + 1)) {
      ++n;
    }
    if (n >= static_cast<int>(streams.size())) break;
    record.WaitForOutput("\x01", 200ms);
  }
  std::this_thread::sleep_for(1s);  // matching completes on the publishers' side too

  // Publish every stream on its schedule from one thread, oldest due first.
  std::vector<Clock::time_point> next(streams.size());
  const auto start = Clock::now();
  for (size_t i = 0; i < streams.size(); ++i) {
    next[i] = start + std::chrono::nanoseconds(
                          static_cast<int64_t>(1e9 / (streams[i].rate_hz * scale) * (i % 7) / 7.0));
  }
  const auto end = start + std::chrono::nanoseconds(static_cast<int64_t>(seconds * 1e9));
  while (true) {
    size_t k = std::min_element(next.begin(), next.end()) - next.begin();
    if (next[k] >= end) break;
    std::this_thread::sleep_until(next[k]);
    if (streams[k].publisher->Publish(streams[k].sample).ok()) {
      ++run.published;
      run.published_bytes += streams[k].bytes;
    }
    next[k] += std::chrono::nanoseconds(static_cast<int64_t>(1e9 / (streams[k].rate_hz * scale)));
  }
  run.publish_s = std::chrono::duration<double>(Clock::now() - start).count();
  std::this_thread::sleep_for(2s);  // the last samples reach the recorder
  record.Signal(SIGINT);
  record.Wait(120s);
  std::smatch m;
  const std::string err = record.err();
  if (std::regex_search(
          err, m, std::regex(R"(recorded (\d+) messages .* dropped (\d+), lost by DDS (\d+))"))) {
    run.recorded = std::stoull(m[1]);
    run.dropped = std::stoull(m[2]);
    run.lost = std::stoull(m[3]);
  } else {
    std::cerr << "recorder output not understood: " << err << "\n";
  }
  FILE* f = std::fopen(run.file.c_str(), "rb");
  if (f) {
    std::fseek(f, 0, SEEK_END);
    run.file_mb = std::ftell(f) / 1e6;
    std::fclose(f);
  }
  run.raw_disk_mbps = RawDiskMBps(dir, run.published_bytes);
  (void)node;
  return run;
}

// The recorder's file side alone: the same 16-robot message mix written through McapWriter as
// fast as it goes (Close() includes fsync), against fwrite+fdatasync of the same byte count.
struct WriterRun {
  std::string compression;
  double mbps = 0, msgs_per_s = 0, ratio = 0, raw_mbps = 0;
};

WriterRun WriterOnly(const std::vector<Stream>& streams, const std::string& compression,
                     const std::string& dir, uint64_t total_bytes) {
  WriterRun run;
  run.compression = compression;
  saviour::bag::WriterOptions options;
  options.compression = saviour::bag::ParseCompression(compression).value();
  const std::string path = dir + "/bag_benchmark_writer.mcap";
  auto writer = saviour::bag::McapWriter::Open(path, options).value();
  for (size_t i = 0; i < streams.size(); ++i) {
    (void)writer->AddChannel(0, streams[i].topic, "cdr", {});
  }
  uint64_t written = 0, messages = 0;
  const auto start = Clock::now();
  uint64_t t = 1;
  // Round-robin over the streams as the live schedule interleaves them (robot after robot).
  while (written < total_bytes) {
    for (int k = 0; k < 20 && written < total_bytes; ++k) {
      for (size_t i = 0; i < streams.size(); ++i) {
        if (k >= static_cast<int>(streams[i].rate_hz)) continue;
        const auto& p = streams[i].payload;
        (void)writer->Write(static_cast<uint16_t>(i), 0, t, t, p.data(), p.size());
        written += p.size();
        ++messages;
        t += 1000;
      }
    }
  }
  (void)writer->Close();
  const double s = std::chrono::duration<double>(Clock::now() - start).count();
  FILE* f = std::fopen(path.c_str(), "rb");
  std::fseek(f, 0, SEEK_END);
  run.ratio = static_cast<double>(std::ftell(f)) / written;
  std::fclose(f);
  std::remove(path.c_str());
  run.mbps = written / s / 1e6;
  run.msgs_per_s = messages / s;
  run.raw_mbps = RawDiskMBps(dir, written);
  return run;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 10;
  std::vector<double> scales = {1, 4, 8};
  std::string dir = "/tmp";
  std::string compression = "zstd";
  int domain = 83;
  bool writer_only = true;
  bool keep = false;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--seconds") {
      seconds = std::stod(v);
    } else if (a == "--scales") {
      scales.clear();
      std::stringstream in(v);
      for (std::string s; std::getline(in, s, ',');) scales.push_back(std::stod(s));
    } else if (a == "--dir") {
      dir = v;
    } else if (a == "--domain") {
      domain = std::stoi(v);
    } else if (a == "--compression") {
      compression = v;
    } else if (a == "--writer-only") {
      writer_only = v == "1" || v == "true";
    } else if (a == "--keep") {
      keep = v == "1" || v == "true";
    } else {
      std::cerr << "unknown argument " << a << "\n";
      return 2;
    }
  }

  saviour::dds::NodeOptions options;
  options.name = "bag_benchmark";
  options.domain_id = domain;
  auto node = saviour::dds::Node::Create(options).value();
  Traffic t;
  t.scans.resize(kRobots);
  t.odoms.resize(kRobots);
  t.images.resize(kRobots);
  t.compressed.resize(kRobots);
  t.batteries.resize(kRobots);
  t.poses.resize(kRobots);
  std::vector<Stream> streams;
  for (int r = 0; r < kRobots; ++r) {
    const std::string ns = "/robot" + std::to_string(r + 1);
    t.scans[r].ranges(std::vector<float>(181, 3.5f));
    t.scans[r].header().frame_id(ns.substr(1) + "/laser");
    TexturedImage(r, &t.images[r]);
    t.compressed[r].format("jpeg");
    t.compressed[r].data(std::vector<uint8_t>(20000, 0x5a));
    auto add = [&](const std::string& topic, double hz, const saviour::dds::TypeSupport& support,
                   const void* sample, const char* qos) {
      auto pub = node->CreateGenericPublisher(ns + topic, support, qos);
      if (!pub.ok()) {
        std::cerr << pub.status().message() << "\n";
        std::exit(1);
      }
      std::vector<uint8_t> payload(Serialised(support, sample));
      payload.resize(support.serialize(sample, payload.data(), payload.size()));
      streams.push_back({ns + topic, hz, pub.value(), sample, payload.size(), std::move(payload)});
    };
    using saviour::dds::TypeSupportOf;
    add("/scan", 10, TypeSupportOf<sensor_msgs::msg::LaserScan>(), &t.scans[r], "sensor_data");
    add("/odom", 20, TypeSupportOf<nav_msgs::msg::Odometry>(), &t.odoms[r], "sensor_data");
    add("/camera/image", 5, TypeSupportOf<sensor_msgs::msg::Image>(), &t.images[r], "sensor_data");
    add("/camera/image/compressed", 1, TypeSupportOf<sensor_msgs::msg::CompressedImage>(),
        &t.compressed[r], "sensor_data");
    add("/battery", 1, TypeSupportOf<sensor_msgs::msg::BatteryState>(), &t.batteries[r],
        "sensor_data");
    add("/pose", 10, TypeSupportOf<geometry_msgs::msg::PoseStamped>(), &t.poses[r], "state");
  }

  if (writer_only) {
    std::printf(
        "| writer only (McapWriter, 16-robot mix) | MB/s | msgs/s | file / data | raw disk MB/s "
        "(same bytes) | writer / disk |\n");
    std::printf("|---|---|---|---|---|---|\n");
    for (const char* c : {"none", "lz4", "zstd"}) {
      const WriterRun w = WriterOnly(streams, c, dir, 1000ull << 20);
      std::printf("| %s | %.0f | %.0f | %.2f | %.0f | %.2f |\n", c, w.mbps, w.msgs_per_s, w.ratio,
                  w.raw_mbps, w.mbps / w.raw_mbps);
      std::fflush(stdout);
    }
    std::printf("\n");
  }

  std::vector<Run> runs;
  int index = 0;
  for (double scale : scales) {
    runs.push_back(RecordOnce(*node, streams, scale, seconds, compression, dir, domain, index++));
    const Run& r = runs.back();
    std::fprintf(stderr,
                 "scale %.0f: published %llu (%.1f MB/s), recorded %llu, dropped %llu, lost %llu, "
                 "disk %.0f MB/s\n",
                 r.scale, static_cast<unsigned long long>(r.published),
                 r.published_bytes / r.publish_s / 1e6, static_cast<unsigned long long>(r.recorded),
                 static_cast<unsigned long long>(r.dropped),
                 static_cast<unsigned long long>(r.lost), r.raw_disk_mbps);
  }

  std::printf(
      "| scale | topics | offered MB/s | offered msgs/s | recorded | missing | dropped (queue) | "
      "lost (DDS) | file MB (%s) | raw disk MB/s (same bytes, fwrite+fdatasync) | offered / disk "
      "|\n",
      compression.c_str());
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Run& r : runs) {
    const double mbps = r.published_bytes / r.publish_s / 1e6;
    std::printf("| %.0fx | %zu | %.1f | %.0f | %llu | %lld | %llu | %llu | %.1f | %.0f | %.2f |\n",
                r.scale, streams.size(), mbps, r.published / r.publish_s,
                static_cast<unsigned long long>(r.recorded),
                static_cast<long long>(r.published) - static_cast<long long>(r.recorded),
                static_cast<unsigned long long>(r.dropped), static_cast<unsigned long long>(r.lost),
                r.file_mb, r.raw_disk_mbps, mbps / r.raw_disk_mbps);
  }

  // Playback timing of the first (nominal) recording (the recorder is gone: nobody listens).
  if (!runs.empty()) {
    auto play = RunProcess({kSaviour, "bag", "play", runs[0].file, "--domain",
                            std::to_string(domain), "--timing", "--quiet", "--no-keyboard"},
                           std::chrono::seconds(static_cast<int>(seconds * 4 + 60)));
    std::printf("\nplayback of the %.0fx recording: %s", runs[0].scale, play.out.c_str());
    if (play.exit_code != 0) std::cerr << play.err;
  }
  for (const Run& r : runs) {
    if (keep) {
      std::printf("kept %s\n", r.file.c_str());
    } else {
      std::remove(r.file.c_str());
    }
  }
  return 0;
}

// saviour-bag (run as `saviour bag ...`): record, play, inspect, repair and convert MCAP
// recordings. Exit codes: 0 success, 1 runtime failure, 2 usage error.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <nlohmann/json.hpp>
#include <regex>

#include "carmen_convert.h"
#include "player.h"
#include "recorder.h"
#include "saviour/bag/mcap.h"

namespace saviour::bag {
namespace {

std::string Size(double bytes) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB"};
  int u = 0;
  while (bytes >= 1024 && u < 4) {
    bytes /= 1024;
    ++u;
  }
  char text[32];
  std::snprintf(text, sizeof(text), u == 0 ? "%.0f %s" : "%.1f %s", bytes, units[u]);
  return text;
}

std::string Time(uint64_t ns) {
  const std::time_t s = static_cast<std::time_t>(ns / 1000000000ull);
  std::tm tm{};
  gmtime_r(&s, &tm);
  char text[64];
  std::strftime(text, sizeof(text), "%Y-%m-%d %H:%M:%S", &tm);
  char full[160];
  std::snprintf(full, sizeof(full), "%s.%09llu UTC (%llu.%09llu)", text,
                static_cast<unsigned long long>(ns % 1000000000ull),
                static_cast<unsigned long long>(ns / 1000000000ull),
                static_cast<unsigned long long>(ns % 1000000000ull));
  return full;
}

int Info(const std::string& path, bool json) {
  auto opened = McapReader::Open(path);
  if (!opened.ok()) {
    std::cerr << "error: " << opened.status().message() << "\n";
    return 1;
  }
  const McapReader& reader = *opened.value();
  std::vector<Problem> problems;
  auto collect = [&](const Problem& p) { problems.push_back(p); };
  Summary summary = reader.ReadSummary(collect);
  std::map<uint16_t, Channel> channels;
  std::map<uint16_t, Schema> schemas;
  Statistics stats;
  std::map<std::string, uint64_t> compression;
  uint64_t compressed = 0, uncompressed = 0;
  bool scanned = false;
  if (summary.present && summary.has_statistics) {
    for (const auto& c : summary.channels) channels[c.id] = c;
    for (const auto& s : summary.schemas) schemas[s.id] = s;
    stats = summary.statistics;
    for (const auto& ci : summary.chunk_indexes) {
      ++compression[ci.compression.empty() ? "none" : ci.compression];
      compressed += ci.compressed_size;
      uncompressed += ci.uncompressed_size;
    }
  } else {
    // No usable summary: count everything the hard way.
    scanned = true;
    bool first = true;
    const ScanResult scan = reader.Scan(
        [&](const MessageView& m, const ScanResult&) {
          ++stats.message_count;
          ++stats.channel_message_counts[m.channel_id];
          if (first || m.log_time_ns < stats.message_start_time_ns) {
            stats.message_start_time_ns = m.log_time_ns;
          }
          if (first || m.log_time_ns > stats.message_end_time_ns) {
            stats.message_end_time_ns = m.log_time_ns;
          }
          first = false;
          return true;
        },
        collect);
    channels = scan.channels;
    schemas = scan.schemas;
    stats.chunk_count = static_cast<uint32_t>(scan.chunks);
    compression = scan.compression_chunks;
    compressed = scan.compressed_bytes;
    uncompressed = scan.uncompressed_bytes;
  }
  const double duration_s =
      stats.message_count > 0
          ? (static_cast<double>(stats.message_end_time_ns) - stats.message_start_time_ns) / 1e9
          : 0.0;
  auto type_of = [&](const Channel& c) {
    if (auto it = c.metadata.find("topic_type"); it != c.metadata.end()) return it->second;
    if (auto it = schemas.find(c.schema_id); it != schemas.end()) return it->second.name;
    return std::string("?");
  };
  auto meta = [](const Channel& c, const char* key) {
    auto it = c.metadata.find(key);
    return it == c.metadata.end() ? std::string() : it->second;
  };
  if (json) {
    nlohmann::ordered_json out;
    out["file"] = path;
    out["size_bytes"] = reader.size();
    out["complete"] = summary.present;
    out["duration_s"] = duration_s;
    out["start_ns"] = stats.message_start_time_ns;
    out["end_ns"] = stats.message_end_time_ns;
    out["messages"] = stats.message_count;
    out["chunks"] = stats.chunk_count;
    out["compression"] = compression;
    out["compressed_bytes"] = compressed;
    out["uncompressed_bytes"] = uncompressed;
    out["topics"] = nlohmann::ordered_json::array();
    for (const auto& [id, c] : channels) {
      auto count = stats.channel_message_counts.count(id) ? stats.channel_message_counts.at(id) : 0;
      out["topics"].push_back(
          {{"topic", c.topic},
           {"type", type_of(c)},
           {"count", count},
           {"encoding", c.message_encoding},
           {"schema_encoding", schemas.count(c.schema_id) ? schemas.at(c.schema_id).encoding : ""},
           {"metadata", c.metadata}});
    }
    out["problems"] = nlohmann::ordered_json::array();
    for (const auto& p : problems)
      out["problems"].push_back({{"offset", p.offset}, {"message", p.message}});
    std::cout << out.dump() << "\n";
    return 0;
  }
  std::printf("Files:             %s\n", path.c_str());
  std::printf("Bag size:          %s\n", Size(static_cast<double>(reader.size())).c_str());
  std::printf("Storage id:        mcap%s\n",
              summary.present ? "" : " (no summary: not closed or damaged)");
  std::printf("Duration:          %.3f s\n", duration_s);
  if (stats.message_count > 0) {
    std::printf("Start:             %s\n", Time(stats.message_start_time_ns).c_str());
    std::printf("End:               %s\n", Time(stats.message_end_time_ns).c_str());
  }
  std::printf("Messages:          %llu\n", static_cast<unsigned long long>(stats.message_count));
  std::string kinds;
  for (const auto& [name, n] : compression) {
    kinds += (kinds.empty() ? "" : ", ") + std::to_string(n) + " " + name;
  }
  std::printf("Chunks:            %u (%s)\n", stats.chunk_count, kinds.c_str());
  if (uncompressed > 0) {
    std::printf("Compression:       %s -> %s (%.1f%%)\n",
                Size(static_cast<double>(uncompressed)).c_str(),
                Size(static_cast<double>(compressed)).c_str(), 100.0 * compressed / uncompressed);
  }
  std::printf("Topic information:\n");
  for (const auto& [id, c] : channels) {
    const uint64_t count =
        stats.channel_message_counts.count(id) ? stats.channel_message_counts.at(id) : 0;
    const double rate = duration_s > 0 && count > 1 ? (count - 1) / duration_s : 0.0;
    std::printf(
        "  Topic: %s | Type: %s | Count: %llu | Rate: %.2f Hz | Serialization: %s | QoS: %s | "
        "Domain: %s\n",
        c.topic.c_str(), type_of(c).c_str(), static_cast<unsigned long long>(count), rate,
        c.message_encoding.c_str(), meta(c, "qos_profile").c_str(), meta(c, "domain_id").c_str());
  }
  for (const auto& p : problems) {
    std::fprintf(stderr, "warning: offset %llu: %s\n", static_cast<unsigned long long>(p.offset),
                 p.message.c_str());
  }
  if (scanned) std::fprintf(stderr, "note: counts come from a full scan of the file\n");
  return 0;
}

WriterOptions WriterFrom(const std::string& compression, size_t chunk_kib, int level) {
  WriterOptions w;
  auto c = ParseCompression(compression);
  if (c.ok()) w.compression = c.value();
  w.chunk_size = chunk_kib * 1024;
  w.zstd_level = level;
  return w;
}

}  // namespace
}  // namespace saviour::bag

int main(int argc, char** argv) {
  using namespace saviour::bag;
  CLI::App app{"saviour bag: record, play, inspect and repair MCAP recordings"};
  app.require_subcommand(1);

  std::string compression = "zstd";
  size_t chunk_kib = 4096;
  int level = 1;
  auto add_writer_options = [&](CLI::App* sub) {
    sub->add_option("--compression", compression, "zstd, lz4 or none")
        ->check(CLI::IsMember({"zstd", "lz4", "none"}));
    sub->add_option("--chunk-size", chunk_kib, "uncompressed KiB per chunk")
        ->check(CLI::Range(1, 1 << 20));
    sub->add_option("--zstd-level", level, "zstd level")->check(CLI::Range(-5, 19));
  };

  RecordOptions record;
  std::string dds;
  auto* rec = app.add_subcommand("record", "record topics into an MCAP file");
  rec->add_option("-o,--output", record.output, "FILE.mcap")->required();
  rec->add_option("--domain", record.domains, "DDS domain to record (repeat for more)")
      ->check(CLI::Range(0, 232))
      ->allow_extra_args(false);
  std::vector<int> domain_range;
  rec->add_option("--domain-range", domain_range,
                  "FIRST LAST: every domain from FIRST to LAST (a mission's station and robots)")
      ->expected(2)
      ->check(CLI::Range(0, 232));
  rec->add_option("topics", record.topics, "topics to record (default: all)");
  rec->add_flag("-a,--all", record.all, "record every topic");
  rec->add_option("-e,--regex", record.regex, "record topics matching this regular expression");
  rec->add_option("-x,--exclude", record.exclude, "do not record topics matching this");
  rec->add_option("--max-bag-size", record.max_file_bytes, "split files at this many bytes");
  rec->add_option("--max-bag-duration", record.max_file_duration_s, "split files after S seconds");
  rec->add_option("--flush-interval", record.flush_interval_s, "write a chunk at least every S s");
  rec->add_option("--duration", record.duration_s, "stop after S seconds (default: Ctrl-C)");
  rec->add_option("--dds", dds, "fastdds or cyclonedds");
  rec->add_flag("-q,--quiet", record.quiet, "no progress output");
  bool fsync_chunks = false;
  rec->add_flag("--fsync", fsync_chunks, "fdatasync after every chunk (survives power loss)");
  add_writer_options(rec);

  PlayOptions play;
  std::vector<std::string> remaps;
  int play_domain = -1;
  auto* ply = app.add_subcommand("play", "publish a recording");
  ply->add_option("file", play.input, "FILE.mcap")->required();
  ply->add_option("--domain", play_domain, "publish everything in this domain")
      ->check(CLI::Range(0, 232));
  ply->add_option("-r,--rate", play.rate, "playback speed factor")->check(CLI::PositiveNumber);
  ply->add_flag("-l,--loop", play.loop, "play again and again");
  ply->add_option("--start-offset", play.start_offset_s, "start S seconds into the recording")
      ->check(CLI::NonNegativeNumber);
  ply->add_option("--duration", play.duration_s, "play S seconds")->check(CLI::PositiveNumber);
  ply->add_option("--topics", play.topics, "only these topics");
  ply->add_option("--remap", remaps, "from:=to (repeatable)")->allow_extra_args(false);
  ply->add_flag("--clock", play.clock, "publish /clock from the recording's time");
  ply->add_option("--clock-hz", play.clock_hz, "/clock rate")->check(CLI::PositiveNumber);
  ply->add_option("--delay", play.delay_s, "wait S seconds for discovery before playing");
  ply->add_option("--keep-alive", play.keep_alive_s,
                  "keep the publishers up S seconds after the last message");
  ply->add_option("--dds", dds, "fastdds or cyclonedds");
  ply->add_flag("-q,--quiet", play.quiet, "no progress output");
  bool no_keyboard = false;
  ply->add_flag("--no-keyboard", no_keyboard, "ignore the keyboard");
  bool timing = false;
  ply->add_flag("--timing", timing, "print the timing error (median, p99) at the end");

  std::string info_file;
  bool info_json = false;
  auto* inf = app.add_subcommand("info", "duration, topics, types, counts, rates, size");
  inf->add_option("file", info_file, "FILE.mcap")->required();
  inf->add_flag("--json", info_json, "one JSON object");

  std::string recover_in, recover_out;
  auto* rcv = app.add_subcommand("recover", "copy every intact message into a complete file");
  rcv->add_option("file", recover_in, "damaged FILE.mcap")->required();
  rcv->add_option("-o,--output", recover_out, "repaired file")->required();
  add_writer_options(rcv);

  std::string filter_in, filter_out, filter_regex;
  std::vector<std::string> filter_topics;
  int filter_domain = -1;
  auto* flt = app.add_subcommand("filter", "copy the chosen channels into a new file");
  flt->add_option("file", filter_in, "FILE.mcap")->required();
  flt->add_option("-o,--output", filter_out, "OUT.mcap")->required();
  flt->add_option("--topics", filter_topics, "keep these topics (default: all)");
  flt->add_option("--regex", filter_regex, "keep topics matching this regular expression");
  flt->add_option("--domain", filter_domain, "keep only channels recorded in this domain");
  add_writer_options(flt);

  CarmenConvertOptions carmen;
  auto* cnv = app.add_subcommand("convert", "convert a CARMEN log into MCAP");
  cnv->add_option("--carmen", carmen.input, "IN.clf")->required();
  cnv->add_option("-o,--output", carmen.output, "OUT.mcap")->required();
  cnv->add_option("--robot", carmen.robot, "robot name: topics /<robot>/scan and /<robot>/odom");
  cnv->add_option("--max-range", carmen.max_range_m, "LaserScan.range_max, m");
  add_writer_options(cnv);

  CLI11_PARSE(app, argc, argv);

  if (*rec) {
    if (domain_range.size() == 2) {
      if (domain_range[0] > domain_range[1]) {
        std::cerr << "saviour bag record: --domain-range " << domain_range[0] << " "
                  << domain_range[1] << ": FIRST is after LAST\n";
        return 2;
      }
      for (int d = domain_range[0]; d <= domain_range[1]; ++d) record.domains.push_back(d);
    }
    if (record.domains.empty()) record.domains = {0};
    record.backend = dds;
    record.writer = WriterFrom(compression, chunk_kib, level);
    record.writer.fsync_on_chunk = fsync_chunks;
    auto stats = Record(record);
    if (!stats.ok()) {
      std::cerr << "error: " << stats.status().message() << "\n";
      return 1;
    }
    const auto& s = stats.value();
    std::string files;
    for (const auto& f : s.files) files += (files.empty() ? "" : ", ") + f;
    std::cerr << "recorded " << s.messages << " messages (" << Size(static_cast<double>(s.bytes))
              << ") on " << s.topics << " topics to " << files << "; dropped " << s.dropped
              << ", lost by DDS " << s.lost << "\n";
    return 0;
  }
  if (*ply) {
    if (play_domain >= 0) play.domain = play_domain;
    for (const auto& r : remaps) {
      const size_t sep = r.find(":=");
      if (sep == std::string::npos || sep == 0 || sep + 2 >= r.size()) {
        std::cerr << "error: --remap '" << r << "': expected from:=to\n";
        return 2;
      }
      play.remaps[r.substr(0, sep)] = r.substr(sep + 2);
    }
    play.backend = dds;
    play.keyboard = !no_keyboard;
    auto stats = Play(play);
    if (!stats.ok()) {
      std::cerr << "error: " << stats.status().message() << "\n";
      return 1;
    }
    auto& s = stats.value();
    if (timing && !s.lateness_ns.empty()) {
      std::sort(s.lateness_ns.begin(), s.lateness_ns.end());
      const auto at = [&](double q) {
        return s.lateness_ns[std::min(s.lateness_ns.size() - 1,
                                      static_cast<size_t>(q * (s.lateness_ns.size() - 1)))];
      };
      std::printf("timing error: median %.1f us, p99 %.1f us, max %.1f us over %zu messages\n",
                  at(0.5) / 1e3, at(0.99) / 1e3, s.lateness_ns.back() / 1e3, s.lateness_ns.size());
    }
    if (!play.quiet) {
      std::cerr << "published " << s.published << " messages";
      if (s.publish_errors) std::cerr << " (" << s.publish_errors << " failed)";
      std::cerr << "\n";
    }
    return s.publish_errors == 0 ? 0 : 1;
  }
  if (*inf) return Info(info_file, info_json);
  if (*rcv) {
    int problems = 0;
    auto kept = Recover(
        recover_in, recover_out, WriterFrom(compression, chunk_kib, level), [&](const Problem& p) {
          ++problems;
          std::cerr << "problem at offset " << p.offset << ": " << p.message << "\n";
        });
    if (!kept.ok()) {
      std::cerr << "error: " << kept.status().message() << "\n";
      return 1;
    }
    std::cerr << "recovered " << kept.value() << " messages into " << recover_out << " ("
              << problems << " problem(s) in the input)\n";
    return 0;
  }
  if (*flt) {
    std::regex pattern;
    try {
      pattern = std::regex(filter_regex.empty() ? ".*" : filter_regex);
    } catch (const std::regex_error& e) {
      std::cerr << "saviour bag filter: --regex '" << filter_regex << "': " << e.what() << "\n";
      return 2;
    }
    auto keep = [&](const Channel& channel) {
      if (!filter_topics.empty() && std::find(filter_topics.begin(), filter_topics.end(),
                                              channel.topic) == filter_topics.end()) {
        return false;
      }
      if (!std::regex_match(channel.topic, pattern)) return false;
      if (filter_domain < 0) return true;
      const auto domain = channel.metadata.find("domain_id");
      return domain != channel.metadata.end() && domain->second == std::to_string(filter_domain);
    };
    int problems = 0;
    auto kept = Filter(filter_in, filter_out, WriterFrom(compression, chunk_kib, level), keep,
                       [&](const Problem& p) {
                         ++problems;
                         std::cerr << "problem at offset " << p.offset << ": " << p.message << "\n";
                       });
    if (!kept.ok()) {
      std::cerr << "error: " << kept.status().message() << "\n";
      return 1;
    }
    std::cerr << "kept " << kept.value() << " messages in " << filter_out << " (" << problems
              << " problem(s) in the input)\n";
    return 0;
  }
  if (*cnv) {
    carmen.writer = WriterFrom(compression, chunk_kib, level);
    auto stats = ConvertCarmen(carmen);
    if (!stats.ok()) {
      std::cerr << "error: " << stats.status().message() << "\n";
      return 1;
    }
    std::cerr << "converted " << stats.value().scans << " scans into " << carmen.output << " (/"
              << carmen.robot << "/scan, /" << carmen.robot << "/odom"
              << (stats.value().skipped_lines ? ", " + std::to_string(stats.value().skipped_lines) +
                                                    " malformed lines skipped"
                                              : "")
              << ")\n";
    return 0;
  }
  return 2;
}

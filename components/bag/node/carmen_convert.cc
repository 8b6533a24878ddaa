#include "carmen_convert.h"

#include <cmath>
#include <fstream>
#include <iostream>
#include <vector>

#include "qos_metadata.h"
#include "saviour/dds/generated_types.h"
#include "saviour/dds/qos.h"
#include "saviour/dds/typed_support.h"
#include "saviour/slam/carmen_reader.h"
#include "schemas.h"

namespace saviour::bag {

uint64_t CarmenTimeNs(double time_s) {
  return time_s > 0 ? static_cast<uint64_t>(std::llround(time_s * 1e9)) : 0;
}

namespace {

void Stamp(uint64_t ns, const std::string& frame, std_msgs::msg::Header* header) {
  header->stamp().sec(static_cast<int32_t>(ns / 1000000000ull));
  header->stamp().nanosec(static_cast<uint32_t>(ns % 1000000000ull));
  header->frame_id(frame);
}

template <class T>
Status Serialize(const T& message, std::vector<uint8_t>* out) {
  const auto& support = dds::TypeSupportOf<T>();
  out->resize(support.serialized_size(&message));
  const size_t n = support.serialize(&message, out->data(), out->size());
  if (n == 0) return Status::Error("cannot serialise a " + support.ros_name);
  out->resize(n);
  return Status();
}

template <class T>
Result<uint16_t> AddChannel(McapWriter& writer, const std::string& topic, int domain) {
  const auto& support = dds::TypeSupportOf<T>();
  auto schema = SchemaForType(support.ros_name);
  if (!schema.ok()) return schema.status();
  auto schema_id =
      writer.AddSchema(schema.value().name, schema.value().encoding, schema.value().data);
  if (!schema_id.ok()) return schema_id.status();
  std::map<std::string, std::string> metadata = {{"topic_type", support.ros_name},
                                                 {"dds_type", support.dds_name},
                                                 {"dds_topic", "rt" + topic},
                                                 {"domain_id", std::to_string(domain)}};
  auto qos = dds::QosProfileSet::BuiltIn().Get("sensor_data");
  if (qos.ok()) PutQos(qos.value(), &metadata);
  return writer.AddChannel(schema_id.value(), topic, "cdr", metadata);
}

}  // namespace

Result<CarmenConvertStats> ConvertCarmen(const CarmenConvertOptions& options) {
  std::ifstream in(options.input);
  if (!in) return Status::Error("cannot read " + options.input);
  auto opened = McapWriter::Open(options.output, options.writer);
  if (!opened.ok()) return opened.status();
  McapWriter& writer = *opened.value();
  const std::string ns = "/" + options.robot;
  auto scan_channel = AddChannel<sensor_msgs::msg::LaserScan>(writer, ns + "/scan", options.domain);
  if (!scan_channel.ok()) return scan_channel.status();
  auto odom_channel = AddChannel<nav_msgs::msg::Odometry>(writer, ns + "/odom", options.domain);
  if (!odom_channel.ok()) return odom_channel.status();

  CarmenConvertStats stats;
  Status failure;
  uint32_t sequence = 0;
  slam::CarmenReadOptions read_options;
  read_options.max_range_m = options.max_range_m;
  sensor_msgs::msg::LaserScan scan;
  nav_msgs::msg::Odometry odom;
  std::vector<uint8_t> bytes;
  const slam::CarmenReadStats read = slam::ReadCarmen(
      in, read_options,
      [&](const slam::CarmenScan& s) {
        if (!failure.ok()) return;
        const uint64_t t = CarmenTimeNs(s.time_s);
        ++sequence;
        Stamp(t, options.robot + "/laser", &scan.header());
        const size_t n = s.scan.ranges_m.size();
        scan.angle_min(static_cast<float>(s.scan.angle_min_rad));
        scan.angle_increment(static_cast<float>(s.scan.angle_increment_rad));
        scan.angle_max(static_cast<float>(s.scan.angle_min_rad +
                                          s.scan.angle_increment_rad * (n > 0 ? n - 1 : 0)));
        scan.time_increment(0.0f);
        scan.scan_time(0.0f);
        scan.range_min(0.0f);
        scan.range_max(static_cast<float>(s.scan.max_range_m));
        scan.ranges(s.scan.ranges_m);
        scan.intensities({});
        failure = Serialize(scan, &bytes);
        if (failure.ok())
          failure = writer.Write(scan_channel.value(), sequence, t, t, bytes.data(), bytes.size());

        Stamp(t, options.robot + "/odom", &odom.header());
        odom.child_frame_id(options.robot + "/base_link");
        auto& pose = odom.pose().pose();
        pose.position().x(s.odometry_pose.x);
        pose.position().y(s.odometry_pose.y);
        pose.position().z(0.0);
        pose.orientation().x(0.0);
        pose.orientation().y(0.0);
        pose.orientation().z(std::sin(s.odometry_pose.theta / 2));
        pose.orientation().w(std::cos(s.odometry_pose.theta / 2));
        if (failure.ok()) failure = Serialize(odom, &bytes);
        if (failure.ok())
          failure = writer.Write(odom_channel.value(), sequence, t, t, bytes.data(), bytes.size());
        ++stats.scans;
      },
      [&](int line, const std::string& message) {
        std::cerr << "warning: " << options.input << ":" << line << ": " << message << "\n";
      });
  stats.skipped_lines = read.skipped;
  if (!failure.ok()) return failure;
  if (Status s = writer.Close(); !s.ok()) return s;
  if (stats.scans == 0) return Status::Error(options.input + ": no FLASER scan in the log");
  return stats;
}

}  // namespace saviour::bag

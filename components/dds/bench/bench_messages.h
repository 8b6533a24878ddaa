// The messages both sides of the DDS benchmarks exchange: the same bytes for the Saviour layer
// and for plain Fast DDS. Header.stamp.sec carries the sample's index; frame_id its role.
#ifndef SAVIOUR_DDS_BENCH_BENCH_MESSAGES_H_
#define SAVIOUR_DDS_BENCH_BENCH_MESSAGES_H_

#include <string>

#include "saviour/dds/generated_types.h"
#include "saviour/dds/typed_support.h"

namespace saviour::bench {

// Payload cases of the foundation issue. Sizes are serialised RTPS payloads.
enum class Case { k64B = 0, kScan720 = 1, k64KiB = 2, kRgb320x240 = 3 };
inline const char* CaseName(Case c) {
  switch (c) {
    case Case::k64B:
      return "64B";
    case Case::kScan720:
      return "scan720";
    case Case::k64KiB:
      return "64KiB";
    case Case::kRgb320x240:
      return "rgb320x240";
  }
  return "?";
}
inline bool IsScan(Case c) { return c == Case::kScan720; }

// Roles in frame_id: "ping" is echoed at once; "burst" only counted; "last" ends a burst and
// is answered with the burst's count in stamp.nanosec.
inline sensor_msgs::msg::Image MakeImage(Case c) {
  sensor_msgs::msg::Image image;
  image.header().frame_id("ping");
  image.encoding("rgb8");
  if (c == Case::kRgb320x240) {
    image.width(320);
    image.height(240);
    image.step(960);
    image.data().assign(320 * 240 * 3, 7);
    return image;
  }
  const size_t target = c == Case::k64B ? 64 : 65536;
  const size_t empty = dds::TypeSupportOf<sensor_msgs::msg::Image>().serialized_size(&image);
  image.data().assign(target - empty, 7);
  image.width(static_cast<uint32_t>(image.data().size()));
  image.height(1);
  return image;
}

inline sensor_msgs::msg::LaserScan MakeScan() {
  sensor_msgs::msg::LaserScan scan;
  scan.header().frame_id("ping");
  scan.angle_min(-3.14159f);
  scan.angle_max(3.14159f);
  scan.angle_increment(6.28318f / 720);
  scan.range_max(20.0f);
  scan.ranges().assign(720, 4.5f);
  return scan;
}

}  // namespace saviour::bench

#endif  // SAVIOUR_DDS_BENCH_BENCH_MESSAGES_H_

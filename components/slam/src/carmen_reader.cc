#include "saviour/slam/carmen_reader.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <istream>
#include <ostream>
#include <sstream>

namespace saviour::slam {
namespace {

// Splits on whitespace without allocating a stream.
std::vector<std::string> Tokens(const std::string& line) {
  std::vector<std::string> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    size_t j = i;
    while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
    if (j > i) out.emplace_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

bool ToDouble(const std::string& s, double* v) {
  errno = 0;
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return errno == 0 && end != s.c_str() && *end == '\0';
}

}  // namespace

bool ParseFlaserLine(const std::string& line, const CarmenReadOptions& options, CarmenScan* out,
                     std::string* error) {
  const std::vector<std::string> tok = Tokens(line);
  if (tok.empty() || tok[0] != "FLASER") {
    *error = "not a FLASER line";
    return false;
  }
  if (tok.size() < 2) {
    *error = "missing beam count";
    return false;
  }
  double nd = 0;
  if (!ToDouble(tok[1], &nd) || nd != std::floor(nd) || nd < 1 || nd > 100000) {
    *error = "bad beam count '" + tok[1] + "'";
    return false;
  }
  const size_t n = static_cast<size_t>(nd);
  // n ranges, 6 pose numbers, timestamp (host and logger timestamp optional).
  if (tok.size() < 2 + n + 7) {
    *error = "truncated: " + std::to_string(tok.size()) + " fields for " + std::to_string(n) +
             " beams, need at least " + std::to_string(2 + n + 7);
    return false;
  }
  CarmenScan s;
  s.scan.ranges_m.resize(n);
  for (size_t i = 0; i < n; ++i) {
    double r;
    if (!ToDouble(tok[2 + i], &r)) {
      *error = "bad range " + std::to_string(i) + " '" + tok[2 + i] + "'";
      return false;
    }
    // NaN and negative stay in the scan: the extractor treats them as invalid beams.
    s.scan.ranges_m[i] = static_cast<float>(r);
  }
  double v[7];
  for (int k = 0; k < 7; ++k) {
    if (!ToDouble(tok[2 + n + k], &v[k]) || !std::isfinite(v[k])) {
      *error = "bad pose/timestamp field '" + tok[2 + n + k] + "'";
      return false;
    }
  }
  double res_deg;
  if (n == 180 || n == 181) {
    res_deg = 1.0;
  } else if (n == 360 || n == 361) {
    res_deg = 0.5;
  } else {
    res_deg = n > 1 ? 180.0 / static_cast<double>(n - 1) : 1.0;
  }
  s.scan.angle_min_rad = -kPi / 2.0;
  s.scan.angle_increment_rad = DegToRad(res_deg);
  s.scan.max_range_m = options.max_range_m;
  s.laser_pose = Pose2(v[0], v[1], v[2]);
  s.odometry_pose = Pose2(v[3], v[4], v[5]);
  s.time_s = v[6];
  *out = std::move(s);
  return true;
}

CarmenReadStats ReadCarmen(std::istream& in, const CarmenReadOptions& options,
                           const std::function<void(const CarmenScan&)>& on_scan,
                           const CarmenProblemCallback& on_problem) {
  CarmenReadStats stats;
  std::string line;
  while (std::getline(in, line)) {
    ++stats.lines;
    size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') {
      ++stats.ignored;
      continue;
    }
    if (line.compare(first, 6, "FLASER") != 0 ||
        (line.size() > first + 6 && !std::isspace(static_cast<unsigned char>(line[first + 6])))) {
      ++stats.ignored;
      continue;
    }
    CarmenScan scan;
    std::string error;
    if (!ParseFlaserLine(line.substr(first), options, &scan, &error)) {
      ++stats.skipped;
      if (on_problem) on_problem(stats.lines, error);
      continue;
    }
    scan.line_number = stats.lines;
    ++stats.scans;
    on_scan(scan);
  }
  return stats;
}

void WriteTumLine(std::ostream& out, double time_s, const Pose2& pose) {
  char buf[256];
  std::snprintf(buf, sizeof(buf), "%.6f %.6f %.6f 0 0 0 %.9f %.9f\n", time_s, pose.x, pose.y,
                std::sin(pose.theta / 2.0), std::cos(pose.theta / 2.0));
  out << buf;
}

}  // namespace saviour::slam

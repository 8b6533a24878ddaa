#include "saviour/comstation/map_raster.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

namespace saviour::comstation {

size_t OccupancyGrid::Count(int8_t value) const {
  return static_cast<size_t>(std::count(data.begin(), data.end(), value));
}

std::string RobotColour(int index) {
  static const char* const kPalette[] = {"#e6194b", "#3cb44b", "#4363d8", "#f58231",
                                         "#911eb4", "#42d4f4", "#f032e6", "#9a6324",
                                         "#469990", "#808000", "#000075", "#aaaa00"};
  const int n = sizeof(kPalette) / sizeof(kPalette[0]);
  return kPalette[((index % n) + n) % n];
}

OccupancyGrid Rasterise(const RasterInput& input, const RasterOptions& options) {
  OccupancyGrid grid;
  grid.resolution_m = options.resolution_m;
  Vec2 lo(1e18, 1e18), hi(-1e18, -1e18);
  bool any = false;
  auto extend = [&](const Vec2& p) {
    if (!IsFinite(p)) return;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    any = true;
  };
  for (const MergedSegment& m : input.segments) {
    extend(m.segment.start);
    extend(m.segment.end);
  }
  for (const Vec2& p : input.trajectory_points) extend(p);
  for (const View& v : input.views) extend(v.robot_pose.position);
  if (!any) return grid;
  lo -= Vec2(options.margin_m, options.margin_m);
  hi += Vec2(options.margin_m, options.margin_m);
  const double w = std::ceil((hi.x() - lo.x()) / options.resolution_m);
  const double h = std::ceil((hi.y() - lo.y()) / options.resolution_m);
  if (w * h > options.max_cells || w <= 0 || h <= 0) return grid;
  grid.origin = lo;
  grid.width = static_cast<int>(w);
  grid.height = static_cast<int>(h);
  // 0 = unknown, 1 = free, 2 = occupied while drawing.
  cv::Mat cells(grid.height, grid.width, CV_8U, cv::Scalar(0));
  auto cell = [&](const Vec2& p) {
    return cv::Point(static_cast<int>(std::floor((p.x() - lo.x()) / options.resolution_m)),
                     static_cast<int>(std::floor((p.y() - lo.y()) / options.resolution_m)));
  };
  for (const View& v : input.views) {
    const Vec2& o = v.robot_pose.position;
    for (const Segment& s : v.segments) {
      if ((s.start - o).norm() > options.max_view_range_m ||
          (s.end - o).norm() > options.max_view_range_m) {
        continue;
      }
      const cv::Point triangle[3] = {cell(o), cell(s.start), cell(s.end)};
      cv::fillConvexPoly(cells, triangle, 3, cv::Scalar(1));
    }
  }
  const int radius =
      std::max(1, static_cast<int>(options.trajectory_radius_m / options.resolution_m));
  for (const Vec2& p : input.trajectory_points) {
    if (IsFinite(p)) cv::circle(cells, cell(p), radius, cv::Scalar(1), cv::FILLED);
  }
  for (const MergedSegment& m : input.segments) {
    cv::line(cells, cell(m.segment.start), cell(m.segment.end), cv::Scalar(2), 1);
  }
  grid.data.resize(static_cast<size_t>(grid.width) * grid.height);
  for (int y = 0; y < grid.height; ++y) {
    const uint8_t* row = cells.ptr<uint8_t>(y);
    for (int x = 0; x < grid.width; ++x) {
      grid.data[static_cast<size_t>(y) * grid.width + x] = row[x] == 0   ? int8_t{-1}
                                                           : row[x] == 1 ? int8_t{0}
                                                                         : int8_t{100};
    }
  }
  return grid;
}

std::vector<uint8_t> GridToPng(const OccupancyGrid& grid) {
  std::vector<uint8_t> png;
  if (grid.width == 0 || grid.height == 0) return png;
  cv::Mat image(grid.height, grid.width, CV_8U);
  for (int y = 0; y < grid.height; ++y) {
    uint8_t* row = image.ptr<uint8_t>(grid.height - 1 - y);  // y up
    for (int x = 0; x < grid.width; ++x) {
      const int8_t v = grid.At(x, y);
      row[x] = v < 0 ? 160 : v == 0 ? 255 : 0;
    }
  }
  cv::imencode(".png", image, png);
  return png;
}

std::vector<uint8_t> GridToOverlayPng(const OccupancyGrid& grid) {
  std::vector<uint8_t> png;
  if (grid.width == 0 || grid.height == 0) return png;
  cv::Mat image(grid.height, grid.width, CV_8UC4);
  for (int y = 0; y < grid.height; ++y) {
    cv::Vec4b* row = image.ptr<cv::Vec4b>(grid.height - 1 - y);
    for (int x = 0; x < grid.width; ++x) {
      const int8_t v = grid.At(x, y);
      // BGRA: uncleared = transparent, free = pale blue wash, occupied = dark.
      row[x] = v < 0    ? cv::Vec4b(0, 0, 0, 0)
               : v == 0 ? cv::Vec4b(250, 235, 220, 255)
                        : cv::Vec4b(40, 40, 40, 255);
    }
  }
  cv::imencode(".png", image, png);
  return png;
}

std::string MapToSvg(const std::vector<MergedSegment>& segments, const std::vector<SvgMark>& marks,
                     double pixels_per_m) {
  Vec2 lo(0, 0), hi(1, 1);
  bool first = true;
  auto extend = [&](const Vec2& p) {
    if (!IsFinite(p)) return;
    if (first) {
      lo = hi = p;
      first = false;
    }
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (const MergedSegment& m : segments) {
    extend(m.segment.start);
    extend(m.segment.end);
  }
  for (const SvgMark& mark : marks) extend(mark.position);
  lo -= Vec2(1, 1);
  hi += Vec2(1, 1);
  const double w = (hi.x() - lo.x()) * pixels_per_m, h = (hi.y() - lo.y()) * pixels_per_m;
  auto px = [&](const Vec2& p) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.1f,%.1f", (p.x() - lo.x()) * pixels_per_m,
                  (hi.y() - p.y()) * pixels_per_m);
    return std::string(buffer);
  };
  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << std::lround(w) << "\" height=\""
      << std::lround(h) << "\" viewBox=\"0 0 " << std::lround(w) << " " << std::lround(h)
      << "\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  for (const MergedSegment& m : segments) {
    if (!IsFinite(m.segment)) continue;
    const std::string a = px(m.segment.start), b = px(m.segment.end);
    svg << "<line x1=\"" << a.substr(0, a.find(',')) << "\" y1=\"" << a.substr(a.find(',') + 1)
        << "\" x2=\"" << b.substr(0, b.find(',')) << "\" y2=\"" << b.substr(b.find(',') + 1)
        << "\" stroke=\"" << RobotColour(m.first_robot) << "\" stroke-width=\"3\"/>\n";
  }
  for (const SvgMark& mark : marks) {
    if (!IsFinite(mark.position)) continue;
    const std::string p = px(mark.position);
    const std::string x = p.substr(0, p.find(',')), y = p.substr(p.find(',') + 1);
    std::string label;
    for (char c : mark.label) {
      if (c == '<')
        label += "&lt;";
      else if (c == '>')
        label += "&gt;";
      else if (c == '&')
        label += "&amp;";
      else if (c == '"')
        label += "&quot;";
      else
        label += c;
    }
    svg << "<circle cx=\"" << x << "\" cy=\"" << y << "\" r=\"6\" fill=\"" << mark.colour
        << "\"/><text x=\"" << x << "\" y=\"" << y << "\" dx=\"8\" font-size=\"14\">" << label
        << "</text>\n";
  }
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace saviour::comstation

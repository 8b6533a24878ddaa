#include "saviour/comstation/map_raster.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

namespace saviour::comstation {
namespace {

RasterInput Room() {
  // A 4 x 3 m room seen from its middle.
  RasterInput input;
  const std::vector<Segment> walls = {{Vec2(0, 0), Vec2(4, 0), 1},
                                      {Vec2(4, 0), Vec2(4, 3), 1},
                                      {Vec2(4, 3), Vec2(0, 3), 1},
                                      {Vec2(0, 3), Vec2(0, 0), 1}};
  for (const Segment& s : walls) input.segments.push_back(MergedSegment{s, 1u, 0});
  input.views.push_back(View{Pose2{Vec2(2, 1.5), 0}, walls});
  input.trajectory_points = {Vec2(2, 1.5)};
  return input;
}

TEST(MapRasterTest, RoomIsFreeInsideOccupiedOnWallsUnknownOutside) {
  const OccupancyGrid grid = Rasterise(Room(), RasterOptions{0.1, 1.0});
  ASSERT_GT(grid.width, 0);
  auto at = [&](double x, double y) {
    return grid.At(static_cast<int>((x - grid.origin.x()) / 0.1),
                   static_cast<int>((y - grid.origin.y()) / 0.1));
  };
  EXPECT_EQ(at(2.0, 1.5), 0);
  EXPECT_EQ(at(1.0, 2.5), 0);
  EXPECT_EQ(at(2.05, 0.05), 100);
  EXPECT_EQ(at(-0.5, -0.5), -1);
  // About 12 m^2 free (the room minus its wall cells).
  const double free_m2 = grid.Count(0) * 0.01;
  EXPECT_GT(free_m2, 10.0);
  EXPECT_LT(free_m2, 13.0);
}

TEST(MapRasterTest, PngDecodesToTheGridSize) {
  const OccupancyGrid grid = Rasterise(Room());
  const std::vector<uint8_t> png = GridToPng(grid);
  const cv::Mat image = cv::imdecode(png, cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, grid.width);
  EXPECT_EQ(image.rows, grid.height);
  const cv::Mat overlay = cv::imdecode(GridToOverlayPng(grid), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(overlay.channels(), 4);
}

TEST(MapRasterTest, EmptyAndHugeInputsGiveAnEmptyGrid) {
  EXPECT_EQ(Rasterise(RasterInput{}).width, 0);
  RasterInput huge;
  huge.segments.push_back(MergedSegment{{Vec2(0, 0), Vec2(1e6, 1e6), 1}, 1u, 0});
  EXPECT_EQ(Rasterise(huge).width, 0);
  EXPECT_TRUE(GridToPng(OccupancyGrid{}).empty());
}

TEST(MapRasterTest, SvgHasOneLinePerSegmentInTheRobotsColourAndEscapesLabels) {
  RasterInput room = Room();
  room.segments[1].first_robot = 1;
  const std::string svg = MapToSvg(room.segments, {{Vec2(2, 1.5), "<robot1>", "#123456"}});
  size_t lines = 0;
  for (size_t p = svg.find("<line"); p != std::string::npos; p = svg.find("<line", p + 1)) ++lines;
  EXPECT_EQ(lines, 4u);
  EXPECT_NE(svg.find(RobotColour(1)), std::string::npos);
  EXPECT_NE(svg.find("&lt;robot1&gt;"), std::string::npos);
  EXPECT_EQ(svg.find("<robot1>"), std::string::npos);
}

}  // namespace
}  // namespace saviour::comstation

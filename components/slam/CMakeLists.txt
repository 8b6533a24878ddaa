# Segment-based 2D SLAM (pure library, no DDS) and its command-line tool.
saviour_library(saviour_slam
  SRCS
    src/carmen_reader.cc
    src/line_extractor.cc
    src/odometry_calibrator.cc
    src/pose_graph.cc
    src/pose_refiner.cc
    src/rotation_estimator.cc
    src/segment_index.cc
    src/segment_map.cc
    src/segment_slam.cc
    src/timing_stats.cc
    src/translation_estimator.cc
    src/types.cc
  PUBLIC_DEPS Eigen3::Eigen)

saviour_executable(saviour-slam
  SRCS tools/slam_main.cc
  DEPS saviour_slam CLI11::CLI11)

saviour_test(slam_test
  SRCS
    src/pose_refiner_test.cc
  DEPS saviour_slam)

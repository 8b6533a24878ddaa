# Segment-based 2D SLAM: the pure library (no DDS), the thin DDS node (node/) and the
# command-line tool saviour-slam (`run` offline on CARMEN logs, `node` live on DDS).
saviour_library(saviour_slam
  SRCS
    src/carmen_reader.cc
    src/line_extractor.cc
    src/map_consistency.cc
    src/odometry_buffer.cc
    src/odometry_calibrator.cc
    src/pose_graph.cc
    src/pose_refiner.cc
    src/rotation_estimator.cc
    src/segment_index.cc
    src/segment_map.cc
    src/segment_slam.cc
    src/slam_option_names.cc
    src/timing_stats.cc
    src/trajectory_metrics.cc
    src/translation_estimator.cc
    src/types.cc
  PUBLIC_DEPS Eigen3::Eigen)

# The DDS side: only node/ includes generated message types.
saviour_library(saviour_slam_node
  SRCS node/conversion.cc node/slam_node.cc node/slam_node_options.cc
  INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/node
  PUBLIC_DEPS saviour_slam saviour_dds)

saviour_executable(saviour-slam
  SRCS tools/slam_main.cc
  DEPS saviour_slam_node CLI11::CLI11)

saviour_test(slam_node_test
  SRCS node/conversion_test.cc node/slam_node_options_test.cc node/slam_node_test.cc
  DEPS saviour_slam_node)

saviour_test(slam_test
  SRCS
    src/carmen_reader_test.cc
    src/line_extractor_test.cc
    src/map_consistency_test.cc
    src/odometry_buffer_test.cc
    src/odometry_calibrator_test.cc
    src/pose_graph_test.cc
    src/pose_refiner_test.cc
    src/rotation_estimator_test.cc
    src/segment_map_test.cc
    src/segment_slam_test.cc
    src/slam_option_names_test.cc
    src/timing_stats_test.cc
    src/translation_estimator_test.cc
  DEPS saviour_slam)
if(TARGET slam_test)
  target_compile_definitions(slam_test PRIVATE
    SAVIOUR_SLAM_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data/slam")
endif()

saviour_benchmark(segment_slam_benchmark
  SRCS benchmark/segment_slam_benchmark.cc
  DEPS saviour_slam)

# The tool end to end on the committed ACES slice (writes a TUM file, prints the summary).
if(SAVIOUR_BUILD_TESTS)
  add_test(NAME saviour_slam_tool_runs_on_aces_slice
    COMMAND saviour-slam run --carmen ${PROJECT_SOURCE_DIR}/tests/data/slam/aces_first150.clf
            --out ${CMAKE_CURRENT_BINARY_DIR}/aces_first150.tum --timing)
  set_tests_properties(saviour_slam_tool_runs_on_aces_slice PROPERTIES
    PASS_REGULAR_EXPRESSION "scans 150" TIMEOUT 60)
  # The consistency report of the slice's reference against itself: every scan paired, walls
  # found (the unit tests check the figures).
  add_test(NAME saviour_slam_consistency_on_aces_slice
    COMMAND saviour-slam consistency
            --carmen ${PROJECT_SOURCE_DIR}/tests/data/slam/aces_first150.clf
            --tum ${PROJECT_SOURCE_DIR}/tests/data/slam/aces_first150.gt.tum
            --tum ${PROJECT_SOURCE_DIR}/tests/data/slam/aces_first150.gt.tum)
  set_tests_properties(saviour_slam_consistency_on_aces_slice PROPERTIES
    PASS_REGULAR_EXPRESSION "scans 150 of 150\n.*\n[^\n]*gt.tum +[1-9][0-9]* +[0-9.]+" TIMEOUT 60)
endif()

# Optional benchmark: the PCL ICP chain the issue compares against (docs/PERFORMANCE.md).
# Needs libpcl-dev (`scripts/setup --with-pcl`); the normal build does not.
if(SAVIOUR_BUILD_BENCHMARKS)
  find_package(PCL 1.10 QUIET COMPONENTS common kdtree search registration)
  if(PCL_FOUND)
    saviour_executable(slam_icp_baseline SRCS benchmark/icp_baseline_main.cc
                       DEPS saviour_slam CLI11::CLI11 ${PCL_LIBRARIES})
    target_include_directories(slam_icp_baseline SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
    target_compile_definitions(slam_icp_baseline PRIVATE ${PCL_DEFINITIONS})
    # GCC 12 flags Eigen's umeyama (inlined from PCL's ICP) with a false -Warray-bounds.
    target_compile_options(slam_icp_baseline PRIVATE -Wno-array-bounds)
  else()
    message(STATUS "PCL not found: slam_icp_baseline (ICP benchmark baseline) is not built")
  endif()
endif()

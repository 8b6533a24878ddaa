# components/simulator: the world — robots, laser, odometry, battery, radio propagation, clock.
# The library is pure (no DDS); node/ is the thin DDS side (saviour-sim).

saviour_library(saviour_simulator
  SRCS
    src/battery.cc
    src/building_generator.cc
    src/camera.cc
    src/diff_drive.cc
    src/explorable_area.cc
    src/geometry.cc
    src/laser.cc
    src/odometry.cc
    src/radio.cc
    src/segment_index.cc
    src/simulation.cc
    src/world.cc
    src/world_file.cc
  PUBLIC_DEPS saviour_dds_api Eigen3::Eigen
  DEPS yaml-cpp)

saviour_test(simulator_unit_test
  SRCS
    src/geometry_test.cc
    src/segment_index_test.cc
    src/laser_test.cc
    src/diff_drive_test.cc
    src/odometry_test.cc
    src/battery_test.cc
    src/radio_test.cc
    src/world_file_test.cc
    src/explorable_area_test.cc
    src/building_generator_test.cc
    src/camera_test.cc
    src/simulation_test.cc
  DEPS saviour_simulator)

# The DDS side: saviour-sim (run through `saviour sim ...`).
saviour_library(saviour_simulator_node
  SRCS node/conversion.cc node/sim_node.cc node/sim_options.cc node/textures.cc
  INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/node
  PUBLIC_DEPS saviour_simulator saviour_dds saviour_opencv)
saviour_executable(saviour-sim SRCS node/main.cc DEPS saviour_simulator_node CLI11::CLI11)

saviour_test(simulator_node_test
  SRCS node/conversion_test.cc node/sim_options_test.cc node/camera_detection_test.cc
  DEPS saviour_simulator_node)
if(TARGET simulator_node_test)
  target_compile_definitions(simulator_node_test PRIVATE
                             SAVIOUR_HAARCASCADES_DIR="${OPENCV_HAARCASCADES_DIR}")
endif()

# Real-time factor and CPU per robot (RESULTS.md).
saviour_benchmark(simulator_benchmark SRCS bench/simulator_benchmark.cc
                  DEPS saviour_simulator_node)
if(TARGET simulator_benchmark)
  target_compile_definitions(simulator_benchmark PRIVATE SAVIOUR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()

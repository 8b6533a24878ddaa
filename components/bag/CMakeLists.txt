# components/bag: MCAP record and replay. The library (MCAP writer/reader, no DDS) is pure;
# node/ is the DDS side: schemas from the type registry, recorder, player, and saviour-bag.
find_path(ZSTD_INCLUDE_DIR zstd.h REQUIRED)
find_library(ZSTD_LIBRARY zstd REQUIRED)
find_path(LZ4_INCLUDE_DIR lz4frame.h REQUIRED)
find_library(LZ4_LIBRARY lz4 REQUIRED)
find_package(ZLIB REQUIRED)

saviour_library(saviour_bag
  SRCS src/mcap_writer.cc src/mcap_reader.cc
  DEPS ${ZSTD_LIBRARY} ${LZ4_LIBRARY} ZLIB::ZLIB
  PUBLIC_DEPS saviour_dds_api)
target_include_directories(saviour_bag PRIVATE ${ZSTD_INCLUDE_DIR} ${LZ4_INCLUDE_DIR})

saviour_test(bag_unit_test SRCS src/mcap_test.cc DEPS saviour_bag)

# The DDS side: schemas from the type registry, recorder, player, CARMEN conversion.
saviour_library(saviour_bag_node
  SRCS node/schemas.cc node/qos_metadata.cc node/recorder.cc node/player.cc
       node/carmen_convert.cc
  INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/node
  PUBLIC_DEPS saviour_bag saviour_dds_registry saviour_idl_model saviour_slam)
saviour_executable(saviour-bag SRCS node/bag_main.cc DEPS saviour_bag_node CLI11::CLI11)

saviour_test(bag_node_test SRCS node/schemas_test.cc node/qos_metadata_test.cc
  node/carmen_convert_test.cc DEPS saviour_bag_node)
if(TARGET bag_node_test)
  target_compile_definitions(bag_node_test PRIVATE
    SAVIOUR_SLAM_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data/slam")
endif()

# Recording throughput against the raw disk, playback timing (docs/PERFORMANCE.md).
if(SAVIOUR_BUILD_BENCHMARKS)
  saviour_executable(bag_benchmark SRCS bench/bag_benchmark.cc
                     DEPS saviour_bag saviour_dds saviour_test_support)
  target_include_directories(bag_benchmark PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
  target_compile_definitions(bag_benchmark PRIVATE SAVIOUR_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  add_dependencies(bag_benchmark saviour-bag saviour)
endif()

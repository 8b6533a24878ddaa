# Integration tests: real processes on real DDS, each test in its own domain ids.
add_library(saviour_test_support STATIC support/subprocess.cc)
target_include_directories(saviour_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)

saviour_executable(dds_peer SRCS dds/dds_peer_main.cc DEPS saviour_dds CLI11::CLI11
                   nlohmann_json::nlohmann_json)
set_target_properties(dds_peer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

saviour_test(dds_multiprocess_test SRCS dds/dds_multiprocess_test.cc
  DEPS saviour_test_support nlohmann_json::nlohmann_json TIMEOUT 90)
add_dependencies(dds_multiprocess_test dds_peer saviour)

# ROS 2 wire compatibility, judged by an independent decoder (npm, installed by scripts/setup).
saviour_executable(wire_fixture SRCS wire/wire_fixture_main.cc DEPS saviour_dds
                   nlohmann_json::nlohmann_json)
set_target_properties(wire_fixture PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
find_program(NODE node REQUIRED)
add_test(NAME WireTest.Ros2StandardTypesDecodeWithFoxgloveReader
         COMMAND ${NODE} ${CMAKE_CURRENT_SOURCE_DIR}/wire/check_ros2_wire.mjs
                 ${CMAKE_BINARY_DIR}/bin ${CMAKE_BINARY_DIR}/tests 41
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/wire)
set_tests_properties(WireTest.Ros2StandardTypesDecodeWithFoxgloveReader PROPERTIES TIMEOUT 180)

# The simulator as a process (saviour-sim through `saviour sim`), observed with the topic tools.
saviour_test(simulator_process_test SRCS simulator/simulator_process_test.cc
  DEPS saviour_test_support nlohmann_json::nlohmann_json TIMEOUT 90)
add_dependencies(simulator_process_test saviour-sim saviour)

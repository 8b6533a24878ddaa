# Integration tests: real processes on real DDS, each test in its own domain ids.
add_library(saviour_test_support STATIC support/subprocess.cc support/virtual_network.cc)
target_include_directories(saviour_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)

saviour_executable(dds_peer SRCS dds/dds_peer_main.cc DEPS saviour_dds CLI11::CLI11
                   nlohmann_json::nlohmann_json)
set_target_properties(dds_peer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

# The vendor conformance suite: every test, for each (publisher vendor, subscriber vendor).
add_executable(dds_multiprocess_test dds/dds_multiprocess_test.cc)
set_target_properties(dds_multiprocess_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
target_compile_options(dds_multiprocess_test PRIVATE ${SAVIOUR_WARNINGS})
target_compile_definitions(dds_multiprocess_test PRIVATE SAVIOUR_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
                           SAVIOUR_TEST_BIN_DIR="${CMAKE_BINARY_DIR}/tests")
target_link_libraries(dds_multiprocess_test PRIVATE saviour_test_support nlohmann_json::nlohmann_json
                      GTest::gtest)
add_dependencies(dds_multiprocess_test dds_peer saviour)
include(GoogleTest)
set(offset 0)
foreach(combination "fastdds;fastdds" "cyclonedds;cyclonedds" "fastdds;cyclonedds" "cyclonedds;fastdds")
  list(GET combination 0 pub)
  list(GET combination 1 sub)
  gtest_discover_tests(dds_multiprocess_test TEST_PREFIX "${pub}_to_${sub}."
    EXTRA_ARGS --pub-dds=${pub} --sub-dds=${sub} --domain-offset=${offset}
    DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 90)
  # Domains 7..30 of the suite move to 137.., 167.., 197..: clear of the simulator's 100-119.
  if(offset EQUAL 0)
    set(offset 130)
  else()
    math(EXPR offset "${offset} + 30")
  endif()
endforeach()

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

# Fast DDS <-> Cyclone DDS for every type in idl/.
saviour_executable(wire_reader SRCS wire/wire_reader_main.cc DEPS saviour_dds
                   nlohmann_json::nlohmann_json)
set_target_properties(wire_reader PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
saviour_test(cross_vendor_test SRCS wire/cross_vendor_test.cc
  DEPS saviour_test_support nlohmann_json::nlohmann_json TIMEOUT 180)
add_dependencies(cross_vendor_test wire_fixture wire_reader)

# Two hosts in network namespaces over a lossy veth link (root), every vendor pair.
add_executable(lossy_link_test net/lossy_link_test.cc)
set_target_properties(lossy_link_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
target_compile_options(lossy_link_test PRIVATE ${SAVIOUR_WARNINGS})
target_compile_definitions(lossy_link_test PRIVATE SAVIOUR_TEST_BIN_DIR="${CMAKE_BINARY_DIR}/tests")
target_link_libraries(lossy_link_test PRIVATE saviour_test_support nlohmann_json::nlohmann_json
                      GTest::gtest GTest::gtest_main)
add_executable(hold_ephemeral_ports support/hold_ephemeral_ports_main.cc)
set_target_properties(hold_ephemeral_ports PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
target_compile_options(hold_ephemeral_ports PRIVATE ${SAVIOUR_WARNINGS})
add_dependencies(lossy_link_test dds_peer hold_ephemeral_ports)
add_test(NAME LossyLinkTest.FastDdsWriters COMMAND lossy_link_test --gtest_filter=*/fastdds_to_*)
add_test(NAME LossyLinkTest.CycloneWriters COMMAND lossy_link_test --gtest_filter=*/cyclonedds_to_*)
add_test(NAME DeafHostTest.NodesStopWhenEveryIncomingPacketIsDropped
         COMMAND lossy_link_test --gtest_filter=DeafHostTest.*)
set_tests_properties(LossyLinkTest.FastDdsWriters LossyLinkTest.CycloneWriters PROPERTIES TIMEOUT 300)
set_tests_properties(DeafHostTest.NodesStopWhenEveryIncomingPacketIsDropped PROPERTIES TIMEOUT 120)
add_test(NAME BusyHostTest.DdsStartsOnAHighDomainWhileEveryEphemeralPortIsTaken
         COMMAND lossy_link_test --gtest_filter=BusyHostTest.DdsStarts*)
add_test(NAME BusyHostTest.AParticipantShutOutOfItsPortsSaysWhy
         COMMAND lossy_link_test --gtest_filter=BusyHostTest.AParticipantShutOut*)
set_tests_properties(BusyHostTest.DdsStartsOnAHighDomainWhileEveryEphemeralPortIsTaken
                     BusyHostTest.AParticipantShutOutOfItsPortsSaysWhy PROPERTIES TIMEOUT 120)

# Every C++ file is clang-formatted (.clang-format, Google base).
find_program(CLANG_FORMAT clang-format)
if(CLANG_FORMAT)
  add_test(NAME StyleTest.SourcesAreClangFormatted
           COMMAND sh -c "git ls-files '*.cc' '*.h' | xargs ${CLANG_FORMAT} --dry-run -Werror"
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
endif()

# The simulator as a process (saviour-sim through `saviour sim`), observed with the topic tools.
saviour_test(simulator_process_test SRCS simulator/simulator_process_test.cc
  DEPS saviour_test_support nlohmann_json::nlohmann_json TIMEOUT 90)
add_dependencies(simulator_process_test saviour-sim saviour)

# saviour launch with real components; the three-host cases build network namespaces (root).
saviour_test(launch_process_test SRCS launch/launch_process_test.cc
  DEPS saviour_test_support nlohmann_json::nlohmann_json TIMEOUT 240)
add_dependencies(launch_process_test saviour-launch saviour-sim saviour)

# The SLAM node against the simulator (tests/slam): saviour-sim, saviour-slam node and a
# scripted driver as separate processes on real Fast DDS (once the node on Cyclone DDS),
# domains 65-70.
saviour_executable(slam_driver SRCS slam/slam_driver_main.cc
                   DEPS saviour_dds CLI11::CLI11 nlohmann_json::nlohmann_json)
set_target_properties(slam_driver PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
saviour_test(slam_process_test SRCS slam/slam_process_test.cc
  DEPS saviour_test_support saviour_simulator nlohmann_json::nlohmann_json TIMEOUT 300)
if(TARGET slam_process_test)
  add_dependencies(slam_process_test saviour-sim saviour-slam saviour slam_driver)
endif()

# Navigation in the simulator: simulator + SLAM + navigation processes, orders from the CLI.
saviour_test(navigation_process_test SRCS navigation/navigation_process_test.cc
  DEPS saviour_test_support nlohmann_json::nlohmann_json TIMEOUT 600)
add_dependencies(navigation_process_test saviour-sim saviour-navigation saviour-slam saviour)

# saviour bag as processes on real DDS; every file is judged by tests/wire/check_mcap.mjs.
saviour_test(bag_process_test SRCS bag/bag_process_test.cc
  DEPS saviour_test_support saviour_slam nlohmann_json::nlohmann_json TIMEOUT 240)
if(TARGET bag_process_test)
  target_compile_definitions(bag_process_test PRIVATE SAVIOUR_NODE="${NODE}")
  add_dependencies(bag_process_test saviour-bag saviour wire_fixture)
endif()

# Replay determinism: a recorded mission's scans played into a fresh SLAM node (domain 225).
saviour_test(slam_replay_test SRCS bag/slam_replay_test.cc
  DEPS saviour_test_support saviour_bag saviour_dds TIMEOUT 300)
add_dependencies(slam_replay_test saviour-bag saviour-slam saviour)

# Victim detection in a simulated mission: simulator, detector node, the ground-truth pose
# fixture (standing in for SLAM) and a scripted driver, as processes (domains 85-86).
saviour_executable(ground_truth_pose_fixture SRCS victims/ground_truth_pose_fixture_main.cc
                   DEPS saviour_dds CLI11::CLI11)
set_target_properties(ground_truth_pose_fixture PROPERTIES
                      RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
saviour_test(victim_process_test SRCS victims/victim_process_test.cc
  DEPS saviour_test_support nlohmann_json::nlohmann_json TIMEOUT 180)
add_dependencies(victim_process_test saviour-sim saviour-victims saviour ground_truth_pose_fixture)

# The mission scenario through saviour launch (launch_configs/test_mission.yaml and
# three_host_mission.yaml), judged by its own report. The three-host case shares the Fast DDS
# case's domains. Its network namespaces should keep them apart (a Fast DDS publisher in a
# namespace was not heard from outside it, shared memory included), but the one time the
# three-host case failed, the two were running together; the cases take turns, so that no
# failure of theirs can come from a shared domain.
saviour_test(mission_launch_test SRCS mission/mission_launch_test.cc
  DEPS saviour_test_support nlohmann_json::nlohmann_json TIMEOUT 400
  RESOURCE_LOCK mission_domains)
add_dependencies(mission_launch_test saviour-launch saviour-sim saviour-slam saviour-navigation
                 saviour-victims saviour-routing saviour-station saviour-bag saviour-report
                 saviour)

# Routing: relaying across the emulated radio with real processes (domains 47-50, 71-74, 223-226).
saviour_test(routing_process_test SRCS routing/routing_process_test.cc
  DEPS saviour_test_support saviour_dds TIMEOUT 400)
add_dependencies(routing_process_test saviour saviour-sim saviour-routing)
# The radio's QoS stress run; CI runs the 20 % loss case, docs/PERFORMANCE.md has the sweep.
saviour_executable(routing_stress SRCS routing/routing_stress_main.cc
  DEPS saviour_test_support saviour_dds CLI11::CLI11)
set_target_properties(routing_stress PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
target_compile_definitions(routing_stress PRIVATE SAVIOUR_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
                           SAVIOUR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(routing_stress saviour saviour-sim saviour-routing)
add_test(NAME RoutingStressTest.TwentyPercentAirLoss
         COMMAND routing_stress --loss 0.2 --seconds 30 --base 71 --air 74)
set_tests_properties(RoutingStressTest.TwentyPercentAirLoss PROPERTIES TIMEOUT 300)
saviour_executable(routing_probe SRCS routing/routing_probe_main.cc DEPS saviour_dds CLI11::CLI11)
set_target_properties(routing_probe PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
saviour_test(routing_hosts_test SRCS routing/routing_hosts_test.cc
  DEPS saviour_test_support nlohmann_json::nlohmann_json TIMEOUT 600)
add_dependencies(routing_hosts_test saviour saviour-sim saviour-routing saviour-launch routing_probe)
# DDS Security with real processes (docs/SECURITY.md): domains 33-40, 42-44, 61-62 and 227.
saviour_test(security_process_test SRCS security/security_process_test.cc
  DEPS saviour_test_support nlohmann_json::nlohmann_json TIMEOUT 600)
add_dependencies(security_process_test dds_peer saviour saviour-keystore saviour-sim
                 saviour-navigation)
# The same over UDP between two network namespaces, with a packet capture (root): subnets
# 10.77.110-113, domain 44.
saviour_test(security_wire_test SRCS security/security_wire_test.cc
  DEPS saviour_test_support nlohmann_json::nlohmann_json TIMEOUT 300)
add_dependencies(security_wire_test dds_peer saviour saviour-keystore)
# The operator station in real headless Chromium (Debian chromium + npm playwright-core, both
# installed by scripts/setup): a mission through saviour launch (tests/station/
# station_mission.yaml, domains 93-95, HTTP port 18085), robots moving, a clicked goal, a victim
# photo. Screenshots land in build/test_artifacts/station.
add_test(NAME StationBrowserTest.MissionInHeadlessChromium
         COMMAND ${NODE} ${CMAKE_CURRENT_SOURCE_DIR}/station/station_browser_test.mjs
                 ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test_artifacts/station
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/station)
set_tests_properties(StationBrowserTest.MissionInHeadlessChromium PROPERTIES TIMEOUT 900)

# saviour station as a process: argument errors, port in use, the read-only rule, SIGINT.
saviour_test(station_process_test SRCS station/station_process_test.cc
  DEPS saviour_test_support TIMEOUT 240)
add_dependencies(station_process_test saviour-station saviour)

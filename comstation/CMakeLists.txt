# comstation/: the operator station (paper section 6) — merged map, victim registry and the
# web interface. The library is pure (Eigen, OpenCV, Boost.Beast, nlohmann-json; no DDS);
# node/ is the thin DDS side (saviour-station, run as `saviour station ...`).

find_package(Boost 1.74 REQUIRED COMPONENTS system)

saviour_library(saviour_comstation
  SRCS src/map_alignment.cc src/map_merger.cc src/map_raster.cc src/station_state.cc
       src/victim_registry.cc src/web_server.cc
  PUBLIC_DEPS saviour_dds_api saviour_opencv Eigen3::Eigen nlohmann_json::nlohmann_json
              Boost::system Threads::Threads)

saviour_test(comstation_unit_test
  SRCS src/map_alignment_test.cc src/map_merger_test.cc src/map_raster_test.cc
       src/station_state_test.cc src/victim_registry_test.cc src/web_server_test.cc
  DEPS saviour_comstation)
if(TARGET comstation_unit_test)
  target_compile_definitions(comstation_unit_test PRIVATE
                             SAVIOUR_WEB_ROOT="${CMAKE_CURRENT_SOURCE_DIR}/web")
endif()

# The DDS side.
saviour_library(saviour_comstation_node
  SRCS node/conversion.cc node/station_node.cc
  INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/node
  PUBLIC_DEPS saviour_comstation saviour_dds)
saviour_executable(saviour-station SRCS node/main.cc DEPS saviour_comstation_node CLI11::CLI11)
target_compile_definitions(saviour-station PRIVATE
                           SAVIOUR_STATION_WEB_ROOT="${CMAKE_CURRENT_SOURCE_DIR}/web")
saviour_test(comstation_node_test SRCS node/conversion_test.cc node/station_node_test.cc
  DEPS saviour_comstation_node)

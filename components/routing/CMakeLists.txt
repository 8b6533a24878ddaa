# components/routing: the paper's routing layer (section 5). The library is pure (no DDS):
# link state, shortest paths, reliable delivery, the journal and the Router core; node/ is the
# DDS side (saviour-routing), the only bridge between a node's own domain and the air.

find_package(ZLIB REQUIRED)

saviour_library(saviour_routing
  SRCS src/duplicate_filter.cc src/journal.cc src/link_state.cc src/reliable_delivery.cc
       src/forwarding_plan.cc src/router.cc src/token_bucket.cc
  PUBLIC_DEPS saviour_dds_api
  DEPS ZLIB::ZLIB yaml-cpp)

saviour_test(routing_unit_test
  SRCS src/duplicate_filter_test.cc src/forwarding_plan_test.cc src/journal_test.cc src/link_state_test.cc
       src/reliable_delivery_test.cc src/router_test.cc src/token_bucket_test.cc
  DEPS saviour_routing)

# The DDS side: saviour-routing (run through `saviour routing ...`).
saviour_library(saviour_routing_node
  SRCS node/conversion.cc node/routing_node.cc
  INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/node
  PUBLIC_DEPS saviour_routing saviour_dds saviour_dds_registry
  DEPS nlohmann_json::nlohmann_json)
saviour_executable(saviour-routing SRCS node/main.cc DEPS saviour_routing_node CLI11::CLI11)
target_compile_definitions(saviour-routing PRIVATE
  SAVIOUR_DEFAULT_ROUTING_RULES="${CMAKE_SOURCE_DIR}/launch_configs/routing.yaml")
saviour_test(routing_node_test SRCS node/conversion_test.cc DEPS saviour_routing_node)

# components/navigation: the paper's potential field (section 3) with the operator's orders.
# The library is pure (Eigen); node/ is the thin DDS side (saviour-navigation).

saviour_library(saviour_navigation
  SRCS src/coverage_grid.cc src/navigator.cc src/occupancy_grid.cc src/potential_field.cc
       src/safety.cc
  PUBLIC_DEPS Eigen3::Eigen)

saviour_test(navigation_unit_test
  SRCS src/coverage_grid_test.cc src/navigator_test.cc src/occupancy_grid_test.cc
       src/potential_field_test.cc
       src/safety_test.cc
  DEPS saviour_navigation)

# The DDS side: saviour-navigation (run through `saviour navigation ...`).
saviour_library(saviour_navigation_node
  SRCS node/conversion.cc node/navigation_node.cc node/navigation_node_options.cc
  INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/node
  PUBLIC_DEPS saviour_navigation saviour_dds)
saviour_executable(saviour-navigation SRCS node/main.cc DEPS saviour_navigation_node CLI11::CLI11)
saviour_test(navigation_node_test SRCS node/conversion_test.cc DEPS saviour_navigation_node)

# The exploration benchmark (docs/PERFORMANCE.md): the field against a frontier baseline,
# in-process on the simulator and SLAM libraries; `saviour navigation-bench`.
saviour_library(saviour_navigation_bench
  SRCS bench/exploration_run.cc bench/frontier_explorer.cc
  INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/bench
  PUBLIC_DEPS saviour_navigation saviour_simulator saviour_slam)
saviour_executable(saviour-navigation-bench SRCS bench/navigation_bench_main.cc
  DEPS saviour_navigation_bench CLI11::CLI11)
target_compile_definitions(saviour-navigation-bench PRIVATE SAVIOUR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
saviour_test(navigation_bench_test
  SRCS bench/frontier_explorer_test.cc bench/exploration_run_test.cc
  DEPS saviour_navigation_bench TIMEOUT 300)

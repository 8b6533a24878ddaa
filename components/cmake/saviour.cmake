# Small helpers so every target in the tree is declared the same way (cf. Abseil's
# absl_cc_library): explicit sources, explicit dependencies, the same warnings.

set(SAVIOUR_WARNINGS -Wall -Wextra -Wshadow -Wnon-virtual-dtor -Wpedantic)
if(SAVIOUR_WERROR)
  list(APPEND SAVIOUR_WARNINGS -Werror)
endif()

# saviour_library(NAME SRCS ... [HDRS_DIR dir] [DEPS ...] [PUBLIC_DEPS ...])
function(saviour_library name)
  cmake_parse_arguments(ARG "" "INCLUDE_DIR" "SRCS;DEPS;PUBLIC_DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SRCS})
  if(NOT ARG_INCLUDE_DIR)
    set(ARG_INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/include)
  endif()
  target_include_directories(${name} PUBLIC ${ARG_INCLUDE_DIR})
  target_compile_options(${name} PRIVATE ${SAVIOUR_WARNINGS})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} PUBLIC ${ARG_PUBLIC_DEPS})
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

# saviour_executable(NAME SRCS ... [DEPS ...]): a program in build/bin. Its symbols are
# exported, so the crash handler (components/dds/src/executor.cc) can name its functions.
function(saviour_executable name)
  cmake_parse_arguments(ARG "" "" "SRCS;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SRCS})
  set_target_properties(${name} PROPERTIES ENABLE_EXPORTS ON)
  target_compile_options(${name} PRIVATE ${SAVIOUR_WARNINGS})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
endfunction()

# saviour_test(NAME SRCS ... [DEPS ...] [LABELS ...] [TIMEOUT s] [RESOURCE_LOCK name]): a
# GoogleTest program registered with CTest. Tests are discovered per case so they show up one
# by one; cases holding the same RESOURCE_LOCK never run at the same time under ctest -j.
function(saviour_test name)
  if(NOT SAVIOUR_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "TIMEOUT;RESOURCE_LOCK" "SRCS;DEPS;LABELS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 60)
  endif()
  add_executable(${name} ${ARG_SRCS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_compile_options(${name} PRIVATE ${SAVIOUR_WARNINGS})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gmock GTest::gtest_main)
  include(GoogleTest)
  # Integration tests find the programs under test and the source tree through these.
  target_compile_definitions(${name} PRIVATE SAVIOUR_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
                             SAVIOUR_TEST_BIN_DIR="${CMAKE_BINARY_DIR}/tests"
                             SAVIOUR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  set(properties TIMEOUT ${ARG_TIMEOUT})
  if(ARG_LABELS)
    list(APPEND properties LABELS "${ARG_LABELS}")
  endif()
  if(ARG_RESOURCE_LOCK)
    list(APPEND properties RESOURCE_LOCK ${ARG_RESOURCE_LOCK})
  endif()
  gtest_discover_tests(${name} PROPERTIES ${properties} DISCOVERY_TIMEOUT 30)
endfunction()

# saviour_benchmark(NAME SRCS ... [DEPS ...]): a Google Benchmark program in build/bin.
function(saviour_benchmark name)
  if(NOT SAVIOUR_BUILD_BENCHMARKS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "" "SRCS;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SRCS})
  target_compile_options(${name} PRIVATE ${SAVIOUR_WARNINGS})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark)
endfunction()

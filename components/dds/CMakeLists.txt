# components/dds: the vendor-neutral pub/sub layer every component uses.

# Headers only: what generated message code needs (MessageTraits) without linking DDS.
add_library(saviour_dds_api INTERFACE)
target_include_directories(saviour_dds_api INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

# JSON/YAML reflection of generated types; no DDS either.
add_library(saviour_dds_reflection INTERFACE)
target_link_libraries(saviour_dds_reflection INTERFACE saviour_dds_api yaml-cpp
                      nlohmann_json::nlohmann_json)

# The built-in QoS profiles are launch_configs/qos.yaml, compiled in.
set(qos_yaml ${CMAKE_SOURCE_DIR}/launch_configs/qos.yaml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${qos_yaml})
file(READ ${qos_yaml} SAVIOUR_QOS_YAML)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/builtin_qos.cc
     CONTENT "// Generated from launch_configs/qos.yaml. Do not edit.\nnamespace saviour::dds {\nextern const char* const kBuiltInQosYaml;\nconst char* const kBuiltInQosYaml = R\"saviour_qos(@SAVIOUR_QOS_YAML@)saviour_qos\";\n}\n"
     @ONLY)

saviour_library(saviour_dds
  SRCS
    src/backend_registry.cc
    src/domain_ports.cc
    src/executor.cc
    src/fake_backend.cc
    src/log.cc
    src/message_conversions.cc
    src/names.cc
    src/node.cc
    src/parameters.cc
    src/qos.cc
    src/stall_watchdog.cc
    src/type_support.cc
    fastdds/fastdds_backend.cc
    cyclonedds/cyclone_serdata.cc
    cyclonedds/cyclonedds_backend.cc
    ${CMAKE_CURRENT_BINARY_DIR}/builtin_qos.cc
  DEPS fastrtps CycloneDDS::ddsc saviour_security
  PUBLIC_DEPS saviour_dds_api saviour_msgs yaml-cpp fmt::fmt Threads::Threads)
# Cyclone's DDS Security plugins: Debian ships them beside libddsc, in a folder of their own
# that is not on the loader's path, so the backend names them by full path.
find_path(CYCLONEDDS_SECURITY_DIR libdds_security_auth.so
          PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian /usr/lib/libddsc0debian
                /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE} /usr/local/lib)
if(NOT CYCLONEDDS_SECURITY_DIR)
  message(WARNING "Cyclone DDS security plugins (libdds_security_auth.so) not found: "
                  "secured Cyclone participants will fail to start")
  set(CYCLONEDDS_SECURITY_DIR "")
endif()
set_source_files_properties(cyclonedds/cyclonedds_backend.cc PROPERTIES COMPILE_DEFINITIONS
                            SAVIOUR_CYCLONEDDS_SECURITY_DIR="${CYCLONEDDS_SECURITY_DIR}")

# Run-time type lookup for tools.
saviour_library(saviour_dds_registry
  SRCS src/type_registry.cc
  PUBLIC_DEPS saviour_dds saviour_msgs_registry)

saviour_test(dds_unit_test
  SRCS
    src/domain_ports_test.cc
    src/message_conversions_test.cc
    src/names_test.cc
    src/qos_test.cc
    src/parameters_test.cc
    src/reflection_test.cc
    src/node_fake_test.cc
  DEPS saviour_dds_registry)

add_subdirectory(tools)

# Latency/throughput of the layer against plain Fast DDS (docs/PERFORMANCE.md).
if(SAVIOUR_BUILD_BENCHMARKS)
  saviour_executable(dds_bench_echo SRCS bench/dds_bench_echo_main.cc
                     DEPS saviour_dds saviour_msgs_fastdds_pubsub)
  saviour_benchmark(dds_benchmark SRCS bench/dds_benchmark.cc
                    DEPS saviour_dds saviour_msgs_fastdds_pubsub saviour_test_support)
  target_include_directories(dds_benchmark PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
  add_dependencies(dds_benchmark dds_bench_echo)
endif()

# components/launch: `saviour launch` — start, watch and stop a mission's processes on one
# host or many. The library is pure (YAML in, processes out); tools/ adds the DDS topic
# watcher for `wait_for` and the command line.

saviour_library(saviour_launch
  SRCS src/launch_file.cc src/network_config.cc src/substitution.cc src/supervisor.cc
  PUBLIC_DEPS saviour_dds_api
  DEPS yaml-cpp saviour_security nlohmann_json::nlohmann_json)

saviour_test(launch_unit_test
  SRCS src/launch_file_test.cc src/network_config_test.cc src/substitution_test.cc
       src/supervisor_test.cc
  DEPS saviour_launch yaml-cpp nlohmann_json::nlohmann_json)

saviour_executable(saviour-launch
  SRCS tools/launch_main.cc tools/dds_topic_watcher.cc tools/shared_memory_cleanup.cc
  DEPS saviour_launch saviour_dds saviour_security CLI11::CLI11)

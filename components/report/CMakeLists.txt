# components/report: the mission report — a run's recording judged against the true world
# (SLAM error, victims, exploration, radio delivery) and written as HTML, SVG and JSON. The
# library is pure (no DDS); tools/ reads the MCAP recording and is `saviour report`.

saviour_library(saviour_report
  SRCS src/mission_score.cc src/report_writer.cc
  PUBLIC_DEPS saviour_dds_api saviour_simulator Eigen3::Eigen nlohmann_json::nlohmann_json)

saviour_test(report_unit_test
  SRCS src/mission_score_test.cc src/report_writer_test.cc
  DEPS saviour_report)

saviour_executable(saviour-report
  SRCS tools/report_main.cc tools/read_recording.cc
  DEPS saviour_report saviour_bag saviour_dds CLI11::CLI11)

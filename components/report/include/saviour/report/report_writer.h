// The mission report: a folder with index.html (what a person reads), report.json (the same
// figures for scripts and tests), map.svg (the true map next to the station's merged map, with
// true and estimated trajectories and the victims), explored.svg (explored fraction over time)
// and victims/*.jpg (each reported victim's snapshot). Pure apart from writing the files.
#ifndef SAVIOUR_REPORT_REPORT_WRITER_H_
#define SAVIOUR_REPORT_REPORT_WRITER_H_

#include <nlohmann/json.hpp>
#include <string>

#include "saviour/dds/status.h"
#include "saviour/report/mission_record.h"
#include "saviour/report/mission_score.h"
#include "saviour/simulator/world.h"

namespace saviour::report {

struct ReportInputs {
  const simulator::World* world = nullptr;
  const MissionRecord* record = nullptr;
  const MissionScore* score = nullptr;
  // The launcher's components.json ({"components": [...]}); null when the run has none.
  nlohmann::json components;
  // One routing node's counters (<run>/routing/<id>.stats.json) per element.
  nlohmann::json radio = nlohmann::json::array();
  std::string recording;  // the MCAP file it was read from, for the record
};

// Creates `directory` if needed and writes the report's files into it.
Status WriteReport(const std::string& directory, const ReportInputs& inputs);

// The parts, for tests and other front ends.
std::string RenderMapSvg(const simulator::World& world, const MissionRecord& record,
                         const MissionScore& score);
std::string RenderExploredSvg(const MissionScore& score);
nlohmann::json ReportJson(const ReportInputs& inputs);
// One paragraph: victims, explored, SLAM error, collisions, delivery.
std::string SummaryText(const ReportInputs& inputs);

}  // namespace saviour::report

#endif  // SAVIOUR_REPORT_REPORT_WRITER_H_

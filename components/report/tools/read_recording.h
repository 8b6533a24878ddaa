// ReadRecording: a mission's MCAP recording (saviour bag record --domain-range over the
// station's and the robots' domains) as a MissionRecord. The station's domain is the one
// /sim/ground_truth was recorded in; a robot's onboard domain the one its /<robot>/scan was.
#ifndef SAVIOUR_REPORT_TOOLS_READ_RECORDING_H_
#define SAVIOUR_REPORT_TOOLS_READ_RECORDING_H_

#include <string>
#include <vector>

#include "saviour/dds/status.h"
#include "saviour/report/mission_record.h"

namespace saviour::report {

// Fails if the file cannot be read as MCAP or holds no ground truth. Damaged chunks and
// samples that do not decode are skipped and described in `problems`.
Result<MissionRecord> ReadRecording(const std::string& path, std::vector<std::string>* problems);

}  // namespace saviour::report

#endif  // SAVIOUR_REPORT_TOOLS_READ_RECORDING_H_

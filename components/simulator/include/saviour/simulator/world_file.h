// Reading world files (launch_configs/worlds/*.yaml). The format is documented in
// components/simulator/README.md. Errors name the file, the line and the reason, e.g.
// "office.yaml:12: walls[3].to: expected [x, y]". Pure functions; thread-safe.
#ifndef SAVIOUR_SIMULATOR_WORLD_FILE_H_
#define SAVIOUR_SIMULATOR_WORLD_FILE_H_

#include <string>

#include "saviour/dds/status.h"
#include "saviour/simulator/world.h"

namespace saviour::simulator {

// Reads and validates the world file at `path`; a file with a `generator:` section yields the
// generated building (building_generator.h) plus whatever else the file lists.
Result<World> LoadWorldFile(const std::string& path);

// As LoadWorldFile, from text; `file_name` only labels errors and World::source.
Result<World> ParseWorld(const std::string& yaml_text, const std::string& file_name);

}  // namespace saviour::simulator

#endif  // SAVIOUR_SIMULATOR_WORLD_FILE_H_

#pragma once
// Provenance of every JSON output (json_text adds it): the build's `git describe`, the command line,
// and when the run started (UTC), so a data file names the code and the command that made it.
#include <string>

#include <nlohmann/json.hpp>

namespace fl {

const char* build_version();                    // generated at build time (cmake/version.cmake)
void set_command_line(int argc, char** argv);   // called once by each program's main
// `PROGRAM --version`: "PROGRAM 0.1.0 (commit <git describe>, <build type> build, <compiler>, <isa>)";
// isa names the instruction set the program's hot loops run with (the caller knows it).
std::string version_text(const std::string& program, const std::string& isa);
const char* project_version();                  // the CMake project's VERSION
const char* build_type();                       // CMAKE_BUILD_TYPE of this build
nlohmann::json provenance();                    // {version, command, started_utc, and the fields set below}
void set_provenance_field(const std::string& key, const nlohmann::json& value);  // e.g. the engine's instruction set

}  // namespace fl

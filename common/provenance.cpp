#include "provenance.hpp"

#include <ctime>

namespace fl {

namespace {
std::string& command() { static std::string c; return c; }
std::string& started() { static std::string s; return s; }
nlohmann::json& extra() { static nlohmann::json e = nlohmann::json::object(); return e; }
}  // namespace

void set_command_line(int argc, char** argv) {
  std::string c;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    const bool quote = a.empty() || a.find_first_of(" \t\"'$") != std::string::npos;
    c += (i ? " " : "") + (quote ? "'" + a + "'" : a);
  }
  command() = c;
  char b[32];
  const std::time_t t = std::time(nullptr);
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  started() = b;
}

#ifndef FL_PROJECT_VERSION
#define FL_PROJECT_VERSION "unknown"
#endif
#ifndef FL_BUILD_TYPE
#define FL_BUILD_TYPE "unknown"
#endif
const char* project_version() { return FL_PROJECT_VERSION; }
const char* build_type() { return FL_BUILD_TYPE; }

std::string version_text(const std::string& program, const std::string& isa) {
#if defined(__clang__)
  const std::string compiler = "clang " __clang_version__;
#elif defined(__GNUC__)
  const std::string compiler = "gcc " __VERSION__;
#else
  const std::string compiler = "unknown compiler";
#endif
  return program + " " + project_version() + " (commit " + build_version() + ", " + build_type() + " build, " + compiler +
         ", instruction set " + isa + ")";
}

nlohmann::json provenance() {
  nlohmann::json p = {{"version", build_version()}, {"release", project_version()}, {"build_type", build_type()}, {"command", command()}, {"started_utc", started()}};
  for (const auto& [k, v] : extra().items()) p[k] = v;
  return p;
}

void set_provenance_field(const std::string& key, const nlohmann::json& value) { extra()[key] = value; }

}  // namespace fl

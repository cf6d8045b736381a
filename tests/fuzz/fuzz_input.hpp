#pragma once
// Shared by the fuzz harnesses: the readers take paths (as the programs do), so each input is
// written to a scratch file unique to the process and read back through the real API. A harness
// returns normally for any input the reader accepts or refuses with an exception; it aborts
// (FUZZ_REQUIRE) only when a property of an accepted input fails — that, a crash, a sanitizer
// report, a hang or a runaway allocation is a finding.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

namespace fl::fuzz {

inline std::string scratch_dir() {
  const char* t = std::getenv("TMPDIR");
  return std::string(t && *t ? t : "/tmp");
}

// Writes the input to "<tmp>/fl-fuzz-<pid>-<name>" and returns the path.
inline std::string input_file(const std::uint8_t* data, std::size_t size, const std::string& name) {
  const std::string path = scratch_dir() + "/fl-fuzz-" + std::to_string(::getpid()) + "-" + name;
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data),
                                                                 static_cast<std::streamsize>(size));
  return path;
}

}  // namespace fl::fuzz

#define FUZZ_REQUIRE(cond)                                                                    \
  do {                                                                                        \
    if (!(cond)) {                                                                            \
      std::fprintf(stderr, "fuzz property failed: %s (%s:%d)\n", #cond, __FILE__, __LINE__); \
      std::abort();                                                                           \
    }                                                                                         \
  } while (0)

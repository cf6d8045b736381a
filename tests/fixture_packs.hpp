#pragma once
// Procedure-O packs shared by the granular tests. ctest makes each one once per run (setup tests
// "fixture: pack N = .., seed ..", FIXTURES_SETUP) with `granular prepare`; a test binary run by
// hand makes a missing one itself (the same procedure O with the default options) and stores it.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <utility>

#include "granular/io/configuration.hpp"
#include "granular/protocols/procedure_o.hpp"

#ifndef FRICTIONLESS_FIXTURE_DIR
#define FRICTIONLESS_FIXTURE_DIR "fixtures"
#endif

namespace fl::granular::testing {

// The test programs' edge: FRICTIONLESS_SIMD, _KERNEL, _ROOTS and _TEAM read once, as granular's main
// reads them (the library reads no environment), so that `FRICTIONLESS_SIMD=avx2 ctest` runs every
// engine of the tests on that instruction set. A bad value fails the test that first asks.
inline const Backend& backend() {
  static const Backend b = resolve_backend(backend_settings([](const char* k) { return std::getenv(k); }));
  return b;
}
inline EngineOptions options() {
  EngineOptions o;
  o.backend = backend();
  return o;
}
inline std::unique_ptr<Engine> engine_of(const Configuration& c) { return continue_engine(c, 0, 1, backend()); }

inline std::string fixture_path(std::size_t N, unsigned long long seed) {
  return std::string(FRICTIONLESS_FIXTURE_DIR) + "/pack_N" + std::to_string(N) + "_s" + std::to_string(seed) + ".cfg";
}

inline const Configuration& fixture_pack(std::size_t N, unsigned long long seed) {
  static std::map<std::pair<std::size_t, unsigned long long>, Configuration> cache;
  const auto key = std::make_pair(N, seed);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  const std::string path = fixture_path(N, seed);
  Configuration c;
  if (std::filesystem::exists(path)) {
    c = read_configuration(path);
  } else {
    PrepareOptions o;
    o.backend = backend();
    o.N = N;
    o.seed = seed;
    auto r = procedure_o(o);
    REQUIRE(r.eq.reached);
    c = snapshot(*r.engine, seed);
    std::filesystem::create_directories(FRICTIONLESS_FIXTURE_DIR);
    write_configuration(path, c);
  }
  return cache.emplace(key, std::move(c)).first->second;
}

}  // namespace fl::granular::testing

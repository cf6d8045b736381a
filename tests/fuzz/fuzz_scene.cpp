// Fuzz harness: the TOML scene reader (`load_scene` + `validate_scene`, toml11 underneath).
// Property of an accepted scene: its full resolved form (`scene_toml`, what --print-scene shows)
// reads back to the same scene — the TOML file, the flags and the printout cannot disagree.
#include "fuzz_input.hpp"
#include "granular/io/scene.hpp"

using namespace fl::granular;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = fl::fuzz::input_file(data, size, "in.toml");
  Scene s;
  try {
    load_scene(path, s);
    validate_scene(s);
  } catch (const std::exception&) {
    return 0;
  }
  const std::string text = scene_toml(s);
  const std::string back = fl::fuzz::input_file(reinterpret_cast<const std::uint8_t*>(text.data()), text.size(), "back.toml");
  Scene t;
  load_scene(back, t);  // an exception here is a finding: our own printout must parse
  validate_scene(t);
  FUZZ_REQUIRE(scene_toml(t) == text);
  return 0;
}

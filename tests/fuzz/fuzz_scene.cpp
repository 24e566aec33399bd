// Fuzz target: scenes::parse_scene on a YAML document (objects of every shape, ground,
// terrain, classes, benchmark and course hints, mesh and PNG references).
//
// Input: the scene file's text; it is parsed as if it were scratch/scene.yaml, so relative
// paths such as scenes/meshes/gable_house.obj resolve into the repository.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "scenes/scene.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string file = (ofn::fuzz::scratch_dir("scene") / "scene.yaml").string();
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  ofn::fuzz::expect_load_or_config_error([&] {
    const ofn::core::ConfigNode root = ofn::core::parse_yaml(text, file);
    ofn::core::Section s(&root, "");
    const ofn::scenes::SceneDesc d = ofn::scenes::parse_scene(s);
    (void)d.triangle_count();
  });
  return 0;
}

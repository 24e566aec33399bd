// Fuzz target: scenes::load_mesh_file (assimp) on OBJ, STL (ASCII and binary), PLY and OFF
// bytes. The first input byte selects the file extension, the rest is the file.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string_view>

#include "scenes/scene.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  // The importer child gets less than a real load (libFuzzer's -timeout is 10 s): a loop or a
  // blow-up inside assimp is reported as a mesh error well before libFuzzer calls it a hang.
  // A valid triangle must load first: without the importer program (not built, not found) every
  // input would end in the same expected error and the target would test nothing.
  static const bool limited = [] {
    ofn::scenes::set_mesh_import_limits({.cpu_seconds = 3, .memory_bytes = 1ULL << 30});
    const auto probe = ofn::fuzz::scratch_dir("mesh") / "probe.obj";
    ofn::fuzz::write_bytes(probe, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    try {
      if (ofn::scenes::load_mesh_file(probe, {"fuzz", 1, 1}, "file").triangles.size() == 1)
        return true;
      std::fprintf(stderr, "ofn fuzz: the probe triangle did not load as one triangle\n");
    } catch (const std::exception& e) {
      std::fprintf(stderr, "ofn fuzz: the probe triangle did not load: %s\n", e.what());
    }
    std::abort();
  }();
  (void)limited;
  static const char* const kExt[] = {".obj", ".stl", ".ply", ".off"};
  const auto& dir = ofn::fuzz::scratch_dir("mesh");
  const auto path = dir / (std::string("m") + kExt[data[0] % 4]);
  ofn::fuzz::write_bytes(path, std::string_view(reinterpret_cast<const char*>(data) + 1, size - 1));
  ofn::fuzz::expect_load_or_config_error([&] {
    const ofn::scenes::MeshData m = ofn::scenes::load_mesh_file(path, {"fuzz", 1, 1}, "file");
    (void)m.triangles.size();
  });
  return 0;
}

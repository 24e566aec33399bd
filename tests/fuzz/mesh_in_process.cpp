// Linked only into fuzz_mesh_inproc (OFN_FUZZ): before the first input, load_mesh_file is
// switched to importing in this process (scenes::set_mesh_import_in_process). No helper
// process per input: about 20 times the executions per second of fuzz_mesh, for the long
// campaign; a crash inside assimp then stops the fuzzer (scripts/fuzz.sh runs it with -fork=1
// -ignore_crashes=1), and its corpus is replayed through the isolated path (fuzz_mesh,
// FuzzReplay.mesh).
#include "scenes/scene.h"

namespace {
[[maybe_unused]] const bool kInProcess = [] {
  ofn::scenes::set_mesh_import_in_process(true);
  return true;
}();
}  // namespace

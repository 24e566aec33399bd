// Linked only into fuzz_mesh_inproc (OFN_FUZZ): pipe2() fails, so scenes::load_mesh_file's
// import_isolated takes its documented fallback and imports in this process ("if the child
// cannot be created, imports in this process"). No fork per input: about 20 times the
// executions per second of fuzz_mesh, for the long campaign; a crash inside assimp then stops
// the fuzzer (scripts/fuzz.sh runs it with -fork=1 -ignore_crashes=1), and its corpus is
// replayed through the isolated path (fuzz_mesh, FuzzReplay.mesh).
#include <cerrno>

extern "C" int pipe2(int* /*fds*/, int /*flags*/) {
  errno = EMFILE;
  return -1;
}

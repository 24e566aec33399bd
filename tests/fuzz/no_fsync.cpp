// Linked only into the libFuzzer executable fuzz_plugin_json (OFN_FUZZ), not into its CI replay
// (fuzz_replay_plugin_json) nor into any program: fsync() returns at once. Each input's run
// writes and commits its output files through core::AtomicFile, whose fsync was a tenth of an
// input's time under ASan; what the target checks is the files' contents after the run, which
// fsync does not change (it only orders the data onto the disk before the rename).
extern "C" int fsync(int /*fd*/) {
  return 0;
}

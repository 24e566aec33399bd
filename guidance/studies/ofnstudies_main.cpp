// ofnstudies FILE --out DIR [--no-timing]: runs one chapter-3 study scenario (docs/studies.md).
// Exit status: 0 done, 2 bad input, 1 internal error.
#include <cstdio>
#include <cstring>
#include <string>

#include "core/config.h"
#include "guidance/studies/runner.h"
#include "guidance/studies/studies.h"

int main(int argc, char** argv) {
  std::string file, out;
  bool timing = true;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--out") == 0 && i + 1 < argc) {
      out = argv[++i];
    } else if (std::strcmp(argv[i], "--no-timing") == 0) {
      timing = false;
    } else if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
      std::printf(
          "usage: ofnstudies STUDY.yaml --out DIR [--no-timing]\n"
          "Runs one study of scenes/studies/study_*.yaml; writes DIR/result.json and "
          "CSVs (docs/studies.md).\n"
          "  --no-timing  write the measured solve times (solve_ms) as null, so that two runs\n"
          "               give byte-identical outputs\n");
      return 0;
    } else if (argv[i][0] == '-') {
      std::fprintf(stderr, "ofnstudies: error: unknown option %s (see --help)\n", argv[i]);
      return 2;
    } else {
      file = argv[i];
    }
  }
  if (file.empty() || out.empty()) {
    std::fprintf(stderr, "usage: ofnstudies STUDY.yaml --out DIR [--no-timing]\n");
    return 2;
  }
  try {
    ofn::studies::run_study_file(file, out, timing);
  } catch (const ofn::core::ConfigError& e) {
    std::fprintf(stderr, "ofnstudies: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ofnstudies: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}

// Helpers for the scene tests: parse a scene from YAML text, write temporary files.
#pragma once

#include <gtest/gtest.h>
#include "tests/test_tmp.h"

#include <filesystem>
#include <fstream>
#include <string>

#include "core/config.h"
#include "scenes/scene.h"

namespace ofn::scenes::testing_util {

inline SceneDesc scene_from_yaml(const std::string& text, const std::string& file = "test.yaml") {
  const core::ConfigNode root = core::parse_yaml(text, file);
  core::Section s(&root, "");
  return parse_scene(s);
}

inline std::filesystem::path temp_file(const std::string& name, const std::string& contents) {
  const std::filesystem::path p = ofn::test::process_tmp() / name;
  std::ofstream f(p, std::ios::binary);
  f << contents;
  return p;
}

inline std::string source_path(const std::string& rel) {
  return (std::filesystem::path(OFN_SOURCE_DIR) / rel).string();
}

}  // namespace ofn::scenes::testing_util

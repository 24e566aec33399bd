// The documented limits (docs/limits.md): exceeding each gives a core::ConfigError that names
// the limit; inputs just inside the cheap limits still load.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>

#include <sys/stat.h>

#include "core/config.h"
#include "scenes/scene.h"
#include "sim/scenario.h"
#include "tests/reliability/reliability_util.h"

namespace {

using namespace ofn::reltest;
using ofn::core::ConfigError;
using ofn::core::ConfigNode;
using ofn::core::SourceLoc;

// Runs f and returns the ConfigError message ("" and a test failure if nothing was thrown).
template <typename F>
std::string config_error(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a ConfigError";
  return "";
}

#define EXPECT_CONTAINS(text, part) \
  EXPECT_NE(std::string(text).find(part), std::string::npos) << "message: " << (text)

TEST(Limits, ConfigFileLargerThanTheLimit) {
  const std::string big(ofn::core::kMaxConfigFileBytes + 1, ' ');
  EXPECT_CONTAINS(config_error([&] { ofn::core::parse_yaml(big, "big.yaml"); }),
                  "file larger than 16777216 bytes");
  const fs::path dir = fresh_dir("limits_big");
  write_text(dir / "big.yaml", big);
  write_text(dir / "top.yaml", "extends: big.yaml\n");
  EXPECT_CONTAINS(config_error([&] { ofn::core::load_yaml_file(dir / "top.yaml"); }),
                  "file larger than 16777216 bytes");
}

TEST(Limits, IncludeOfADeviceOrFifoIsRefusedNotRead) {
  // Regression (found while fuzzing the scenario loader): /dev/zero has no size, and was read
  // until memory ran out. Issue 16 defect 17: a FIFO as the scenario, an `extends:` target or a
  // `scene:` file blocked forever in open(). Only regular files are read.
  const fs::path dir = fresh_dir("limits_dev");
  write_text(dir / "top.yaml", "extends: /dev/zero\n");
  EXPECT_CONTAINS(config_error([&] { ofn::core::load_yaml_file(dir / "top.yaml"); }),
                  "expected a regular file, got a character device: /dev/zero");
  ASSERT_EQ(::mkfifo((dir / "fifo.yaml").c_str(), 0600), 0);
  EXPECT_CONTAINS(config_error([&] { ofn::core::load_yaml_file(dir / "fifo.yaml"); }),
                  "got a FIFO (named pipe)");
  write_text(dir / "ext.yaml", "extends: fifo.yaml\n");
  EXPECT_CONTAINS(config_error([&] { ofn::core::load_yaml_file(dir / "ext.yaml"); }),
                  "got a FIFO (named pipe)");
  write_text(dir / "scene.yaml", "scene: fifo.yaml\n");
  EXPECT_CONTAINS(config_error([&] { ofn::sim::load_scenario(dir / "scene.yaml", {}, {}, false); }),
                  "got a FIFO (named pipe)");
  EXPECT_CONTAINS(config_error([&] { ofn::core::load_yaml_file(dir); }), "got a directory");
}

TEST(Limits, LargeDocumentIsRefusedBeforeItsTreeIsBuilt) {
  // Issue 16 defect 7: a 16 MiB flow list of zeros reached 2.4-4.3 GB RSS and 12-23 s before the
  // node limit refused it, because yaml-cpp's tree was built first. The nodes are now counted
  // on yaml-cpp's event stream: refused within the time of a parse, in bounded memory. (Time and
  // memory are checked by the fuzz campaign's figures, not here; this checks the message and
  // that it is no longer about aliases.)
  std::string t = "[0";
  t.reserve(ofn::core::kMaxConfigFileBytes);
  while (t.size() + 2 < ofn::core::kMaxConfigFileBytes - 1) t += ",0";
  t += "]";
  const std::string m = config_error([&] { ofn::core::parse_yaml(t, "zeros.yaml"); });
  EXPECT_CONTAINS(m, "document too large: more than 2000000 nodes");
  EXPECT_EQ(m.find("alias"), std::string::npos) << m;
  EXPECT_CONTAINS(m, "zeros.yaml:1:");
}

TEST(Limits, SecondDocumentAndNonUtf8AreBadInput) {
  // A second YAML document was silently ignored; non-UTF-8 text passed `validate`, then failed
  // mid-run when written to JSON (issue 16 defect 6).
  EXPECT_CONTAINS(config_error([&] { ofn::core::parse_yaml("a: 1\n---\nb: 2\n", "two.yaml"); }),
                  "two.yaml:2:1: a second YAML document");
  EXPECT_CONTAINS(config_error([&] { ofn::core::parse_yaml("name: b\xff\n", "bad.yaml"); }),
                  "bad.yaml:1:8: not UTF-8 text");
  EXPECT_CONTAINS(config_error([&] { ofn::core::parse_yaml("a: 1\nn: \xc0\xaf\n", "o.yaml"); }),
                  "o.yaml:2:4: not UTF-8");  // an overlong form
  EXPECT_NO_THROW(ofn::core::parse_yaml("name: caf\xc3\xa9 \xe2\x9c\x88\n", "ok.yaml"));
}

TEST(Limits, IncludeDepth) {
  // f0 extends f1 extends ... extends f{n-1}: 16 files load, 17 exceed kMaxIncludeDepth.
  auto chain = [](int n) {
    const fs::path dir = fresh_dir("limits_depth_" + std::to_string(n));
    for (int i = 0; i < n; ++i) {
      std::string text = "k" + std::to_string(i) + ": " + std::to_string(i) + "\n";
      if (i + 1 < n) text += "extends: f" + std::to_string(i + 1) + ".yaml\n";
      write_text(dir / ("f" + std::to_string(i) + ".yaml"), text);
    }
    return dir / "f0.yaml";
  };
  ASSERT_EQ(ofn::core::kMaxIncludeDepth, 16);
  const ConfigNode ok = ofn::core::load_yaml_file(chain(16));
  ASSERT_NE(ok.find("k15"), nullptr);
  EXPECT_EQ(ok.find("k15")->text(), "15");
  EXPECT_CONTAINS(config_error([&] { ofn::core::load_yaml_file(chain(17)); }),
                  "includes nested deeper than 16");
}

TEST(Limits, NestingDepthFlowAndBlock) {
  ASSERT_EQ(ofn::core::kMaxNodeDepth, 64);
  auto flow = [](int n) { return std::string(n, '[') + "1" + std::string(n, ']'); };
  EXPECT_NO_THROW(ofn::core::parse_yaml(flow(60), "flow.yaml"));
  EXPECT_CONTAINS(config_error([&] { ofn::core::parse_yaml(flow(65), "flow.yaml"); }),
                  "nesting deeper than 64 levels");
  auto block = [](int n) {
    std::string t;
    for (int i = 0; i < n; ++i) t += std::string(static_cast<std::size_t>(i), ' ') + "a:\n";
    return t + std::string(static_cast<std::size_t>(n), ' ') + "b: 1\n";
  };
  EXPECT_NO_THROW(ofn::core::parse_yaml(block(60), "block.yaml"));
  EXPECT_CONTAINS(config_error([&] { ofn::core::parse_yaml(block(70), "block.yaml"); }),
                  "nesting deeper than 64 levels");
}

TEST(Limits, AliasExpansionIsBounded) {
  // "Billion laughs": 10^7 scalars through aliases, over the 2,000,000-node limit.
  std::string t = "l0: &l0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= 6; ++i) {
    t += "l" + std::to_string(i) + ": &l" + std::to_string(i) + " [";
    for (int j = 0; j < 10; ++j) t += (j ? ", *l" : "*l") + std::to_string(i - 1);
    t += "]\n";
  }
  EXPECT_CONTAINS(config_error([&] { ofn::core::parse_yaml(t, "laughs.yaml"); }),
                  "document too large");
}

// Parses a scene from an in-memory tree.
ofn::scenes::SceneDesc scene_of(const ConfigNode& root) {
  ofn::core::Section s(&root, "");
  return ofn::scenes::parse_scene(s);
}

ConfigNode scalar(const std::string& v) {
  return ConfigNode::scalar(v, SourceLoc{"t.yaml", 1, 1});
}

ConfigNode vec(std::initializer_list<double> xs) {
  ConfigNode s = ConfigNode::sequence({"t.yaml", 1, 1});
  for (double x : xs) s.push_back(scalar(std::to_string(x)));
  return s;
}

ConfigNode box(std::size_t i) {
  ConfigNode o = ConfigNode::map({"t.yaml", static_cast<int>(i + 1), 1});
  o.set("name", scalar("b" + std::to_string(i)));
  o.set("shape", scalar("box"));
  o.set("class", scalar("building"));
  o.set("center",
        vec({static_cast<double>(i % 1000) * 3.0, static_cast<double>(i / 1000) * 3.0, 1}));
  o.set("size", vec({1, 1, 1}));
  return o;
}

TEST(Limits, SceneObjectCount) {
  ASSERT_EQ(ofn::scenes::kMaxObjects, 100'000u);
  ConfigNode root = ConfigNode::map({"t.yaml", 1, 1});
  ConfigNode objs = ConfigNode::sequence({"t.yaml", 1, 1});
  for (std::size_t i = 0; i < ofn::scenes::kMaxObjects; ++i) objs.push_back(box(i));
  root.set("objects", objs);
  EXPECT_EQ(scene_of(root).objects.size(), ofn::scenes::kMaxObjects);
  root.find("objects")->push_back(box(ofn::scenes::kMaxObjects));
  EXPECT_CONTAINS(config_error([&] { scene_of(root); }), "too many objects (limit 100000)");
}

TEST(Limits, HeightFieldSideAndSamples) {
  auto terrain = [](double nx, double ny) {
    return ofn::core::parse_yaml("terrain: {origin: [0, 0], size: [10, 10], samples: [" +
                                     std::to_string(nx) + ", " + std::to_string(ny) +
                                     "], heights: [0, 0, 0, 0]}\n",
                                 "t.yaml");
  };
  EXPECT_NO_THROW(scene_of(terrain(2, 2)));
  EXPECT_CONTAINS(config_error([&] { scene_of(terrain(2050, 2)); }), "samples");
  EXPECT_CONTAINS(config_error([&] { scene_of(terrain(2049, 2)); }),
                  "expected a list of 4098 to 4098 numbers, got 4");
  EXPECT_CONTAINS(config_error([&] { scene_of(terrain(1100, 1100)); }), "at most 1050625 samples");
}

// A binary STL of `n` non-degenerate triangles (a strip), written to `path`.
void write_strip_stl(const fs::path& path, std::uint32_t n) {
  std::string b(80, '\0');
  auto put_u32 = [&](std::uint32_t v) { b.append(reinterpret_cast<const char*>(&v), 4); };
  auto put_f = [&](float v) { b.append(reinterpret_cast<const char*>(&v), 4); };
  put_u32(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    const float x = static_cast<float>(i / 2), up = static_cast<float>(i % 2);
    for (float v : {0.f, 0.f, 1.f}) put_f(v);
    for (float v : {x, 0.f, 0.f, x + 1, up, 0.f, x, 1.f, 0.f}) put_f(v);
    b.append(2, '\0');
  }
  write_text(path, b);
}

TEST(Limits, SceneTriangleCount) {
  // 51 objects of a 100,000-triangle mesh: 5.1 million triangles, over the 5 million limit.
  ASSERT_EQ(ofn::scenes::kMaxSceneTriangles, 5'000'000u);
  const fs::path dir = fresh_dir("limits_triangles");
  write_strip_stl(dir / "strip.stl", 100'000);
  std::string text = "objects:\n";
  for (int i = 0; i < 51; ++i)
    text += "  - {name: m" + std::to_string(i) +
            ", shape: mesh, class: building, file: strip.stl, position: [0, " +
            std::to_string(3 * i) + ", 0]}\n";
  write_text(dir / "scene.yaml", text);
  EXPECT_CONTAINS(config_error([&] { ofn::scenes::load_scene_file(dir / "scene.yaml"); }),
                  "more than the limit of 5000000");
}

TEST(Limits, RunLength) {
  const fs::path dir = fresh_dir("limits_run");
  write_text(dir / "s.yaml",
             "scene: {ground: {height: 0}}\nmission: {start: [0, 0, 10], "
             "waypoints: [[10, 0, 10]]}\n");
  auto load = [&](std::vector<std::string> sets) {
    return ofn::sim::load_scenario(dir / "s.yaml", sets, std::nullopt, false);
  };
  EXPECT_EQ(load({"run.duration=86400 s"}).run.n_ticks, 8'640'000);
  EXPECT_CONTAINS(config_error([&] { load({"run.duration=86401 s"}); }), "duration");
  EXPECT_EQ(load({"run.base_step=1e-5 s", "run.duration=1000 s",
                  "run.rates={guidance: 10 Hz, control: 100 Hz, nav: 100 Hz, log: 10 Hz}"})
                .run.n_ticks,
            100'000'000);
  EXPECT_CONTAINS(config_error([&] {
                    load({"run.base_step=1e-5 s", "run.duration=1000.01 s",
                          "run.rates={guidance: 10 Hz, control: 100 Hz, nav: 100 Hz, log: 10 Hz}"});
                  }),
                  "run longer than the limit of 1e8 ticks");
}

}  // namespace

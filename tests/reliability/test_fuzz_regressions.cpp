// Regression tests for the bugs fuzzing found (tests/fuzz; the crashing inputs are also in the
// seed corpus): each input now gives a core::ConfigError (or the round trip holds).
#include <gtest/gtest.h>

#include "core/config.h"
#include "scenes/scene.h"
#include "tests/reliability/reliability_util.h"

namespace {

using namespace ofn::reltest;

// Writes a fuzz_mesh corpus input (first byte: the extension selector) as a mesh file.
fs::path mesh_from_corpus(const std::string& corpus_name, const std::string& ext) {
  const std::string bytes = read_text(source_path("tests/fuzz/corpus/mesh/" + corpus_name));
  EXPECT_GT(bytes.size(), 1u) << corpus_name;
  const fs::path dir = fresh_dir("fuzz_regress_" + corpus_name);
  write_text(dir / ("m" + ext), bytes.substr(1));
  return dir / ("m" + ext);
}

std::string mesh_error(const fs::path& p) {
  try {
    ofn::scenes::load_mesh_file(p, {"scene.yaml", 3, 5}, "objects.0.file");
  } catch (const ofn::core::ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a ConfigError for " << p;
  return "";
}

TEST(FuzzRegressions, PlyHeaderDeclaringTwoBillionVerticesIsRejected) {
  // Was: assimp allocated the declared count, > 2 GB for a 120-byte file.
  EXPECT_NE(mesh_error(mesh_from_corpus("bad_huge.ply.bin", ".ply"))
                .find("declares 2000000000 vertex elements"),
            std::string::npos);
}

TEST(FuzzRegressions, MalformedPlyHeaderIsRejected) {
  // Was: assimp's PLY reader looped forever (libFuzzer timeout).
  EXPECT_NE(mesh_error(mesh_from_corpus("regress_ply_header_hang.ply.bin", ".ply"))
                .find("malformed PLY header line"),
            std::string::npos);
}

TEST(FuzzRegressions, OffFaceWithBadIndexIsRejected) {
  // Was: an assertion (abort) in assimp's triangulation of the face the OFF reader left.
  const std::string e = mesh_error(mesh_from_corpus("regress_off_bad_index.off.bin", ".off"));
  EXPECT_NE(e.find("scene.yaml:3:5"), std::string::npos) << e;
}

TEST(FuzzRegressions, ValidMeshesStillLoad) {
  // One triangle in each format the fuzz corpus seeds.
  for (const auto& [name, ext] :
       std::vector<std::pair<std::string, std::string>>{{"tri.obj.bin", ".obj"},
                                                        {"tri_ascii.stl.bin", ".stl"},
                                                        {"tri_binary.stl.bin", ".stl"},
                                                        {"tri.ply.bin", ".ply"},
                                                        {"tri_binary.ply.bin", ".ply"},
                                                        {"tri.off.bin", ".off"}}) {
    const auto m = ofn::scenes::load_mesh_file(mesh_from_corpus(name, ext), {}, "file");
    EXPECT_EQ(m.triangles.size(), 1u) << name;
  }
}

TEST(FuzzRegressions, ImporterFailureInsideAssimpIsAnErrorNotACrash) {
  // Was: a SEGV inside libassimp (fuzz_mesh in CI, after every header check passed) took the
  // whole process down. assimp now runs in a child process with CPU and memory limits; make
  // it fail on purpose (no memory beyond what the process has mapped) and check that the
  // failure comes back as a located ConfigError and the next load works again.
  const fs::path good = mesh_from_corpus("tri.obj.bin", ".obj");
  const ofn::scenes::MeshImportLimits saved = ofn::scenes::mesh_import_limits();
  ofn::scenes::set_mesh_import_limits({.cpu_seconds = 10, .memory_bytes = 0});
  const std::string e = mesh_error(good);
  ofn::scenes::set_mesh_import_limits(saved);
  EXPECT_NE(e.find("scene.yaml:3:5"), std::string::npos) << e;
  EXPECT_NE(e.find("mesh file"), std::string::npos) << e;
  EXPECT_NE(e.find("m.obj"), std::string::npos) << e;
  EXPECT_EQ(ofn::scenes::load_mesh_file(good, {}, "file").triangles.size(), 1u);
}

TEST(FuzzRegressions, QuestionMarkInAFlowSequenceRoundTrips) {
  // Was: to_yaml wrote [i=? x] unquoted, which yaml-cpp cannot read back, so a resolved
  // scenario could not be re-run.
  ofn::core::ConfigNode root = ofn::core::parse_yaml("a: 1\n", "t.yaml");
  ofn::core::apply_override(root, "k=- i=? x");  // the fuzzer's input: a block list, plain
  root.find("k")->push_back(ofn::core::ConfigNode::scalar("y ?", {}));
  root.find("k")->push_back(ofn::core::ConfigNode::scalar("t= m=?+", {}));  // second finding
  root.find("k")->push_back(ofn::core::ConfigNode::scalar("plain", {}));
  ASSERT_FALSE(root.find("k")->items()[0].quoted());
  const std::string once = root.to_yaml();
  ofn::core::ConfigNode again;
  ASSERT_NO_THROW(again = ofn::core::parse_yaml(once, "resolved.yaml")) << once;
  EXPECT_EQ(again.to_yaml(), once);
  ASSERT_NE(again.find("k"), nullptr);
  ASSERT_EQ(again.find("k")->items().size(), 4u);
  EXPECT_EQ(again.find("k")->items()[2].text(), "t= m=?+");
  EXPECT_EQ(again.find("k")->items()[0].text(), "i=? x");
  EXPECT_EQ(again.find("k")->items()[1].text(), "y ?");
}

TEST(FuzzRegressions, OverrideKeyThatIsNotAnIdentifierIsRejected) {
  // Was (tests/fuzz/known_failures/override_roundtrip_map_key.txt): `--set` accepted any key,
  // and to_yaml() then wrote a map key parse_yaml rejects (the key NULL), so the resolved
  // scenario could not be re-run. Keys are now identifiers that are not YAML's null.
  ofn::core::ConfigNode root = ofn::core::parse_yaml("a: 1\n", "t.yaml");
  for (const std::string& bad : {std::string("\0NULL=1", 7), std::string("a.b c=1"),
                                 std::string("a.\"q\"=1"), std::string("x:y=2")}) {
    try {
      ofn::core::apply_override(root, bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const ofn::core::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("may only hold letters"), std::string::npos) << e.what();
    }
  }
  // The fuzzer's input (corpus/override/regress_override_key_null.txt): the key NULL, which
  // YAML reads as null, so the resolved file had a null map key.
  EXPECT_THROW(ofn::core::apply_override(root, "NULL==[[0,0,10]0]"), ofn::core::ConfigError);
  EXPECT_THROW(ofn::core::apply_override(root, "a.null=1"), ofn::core::ConfigError);
  ofn::core::apply_override(root, "run.rates.guidance=2");
  ofn::core::apply_override(root, "events.0.t=3");
  ofn::core::apply_override(root, "guidance.intoptoa.solver.ipopt.mu-oracle=quality");
  const std::string once = root.to_yaml();
  EXPECT_EQ(ofn::core::parse_yaml(once, "resolved.yaml").to_yaml(), once);
}

TEST(FuzzRegressions, AFileIncludedThroughManyAliasesIsBoundedAsOneDocument) {
  // Was (corpus/scenario/regress_alias_include_fanout.yaml, a fuzz_scenario timeout): a 1.3 kB
  // scenario whose nested aliases each held `extends: scenes/village.yaml` read and parsed the
  // village file once per copy, 4.7 s for one load. A file is now parsed once per composition,
  // and the composed tree is bounded like one document: 2,000,000 nodes.
  const fs::path dir = fresh_dir("fuzz_regress_fanout");
  std::string big = "values: [";
  for (int i = 0; i < 100000; ++i) big += (i ? ",1" : "1");
  big += "]\n";
  write_text(dir / "big.yaml", big);  // about 100,000 nodes
  std::string top = "a: &x {extends: big.yaml}\n";
  for (int i = 0; i < 30; ++i) top += "b" + std::to_string(i) + ": *x\n";  // 31 copies
  write_text(dir / "top.yaml", top);
  try {
    ofn::core::load_yaml_file(dir / "top.yaml");
    ADD_FAILURE() << "a composition of 3.1 million nodes was accepted";
  } catch (const ofn::core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("composition too large: more than 2000000 nodes"),
              std::string::npos)
        << e.what();
    EXPECT_EQ(e.key(), "extends");
  }
  // Three copies (about 300,000 nodes) compose, each a whole copy of the included file.
  top = "a: &x {extends: big.yaml}\n";
  for (int i = 0; i < 2; ++i) top += "b" + std::to_string(i) + ": *x\n";
  write_text(dir / "three.yaml", top);
  const ofn::core::ConfigNode root = ofn::core::load_yaml_file(dir / "three.yaml");
  for (const char* k : {"a", "b0", "b1"}) {
    ASSERT_NE(root.find(k), nullptr) << k;
    ASSERT_NE(root.find(k)->find("values"), nullptr) << k;
    EXPECT_EQ(root.find(k)->find("values")->items().size(), 100000u) << k;
  }
}

}  // namespace

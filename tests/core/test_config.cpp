#include <gtest/gtest.h>
#include "tests/test_tmp.h"

#include <filesystem>
#include <fstream>

#include "core/atomic_file.h"
#include "core/config.h"
#include "core/rng.h"
#include "core/text.h"

namespace fs = std::filesystem;
using ofn::core::ConfigError;
using ofn::core::ConfigNode;
using ofn::core::Dim;
using ofn::core::Range;
using ofn::core::Section;

namespace {

fs::path temp_dir(const std::string& name) {
  return ofn::test::fresh_tmp_dir("core_" + name);
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

// Expects `f` to throw a ConfigError whose message contains every fragment.
template <typename F>
void expect_error(F f, std::initializer_list<std::string> fragments) {
  try {
    f();
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    for (const auto& frag : fragments)
      EXPECT_NE(std::string(e.what()).find(frag), std::string::npos)
          << "message '" << e.what() << "' lacks '" << frag << "'";
  }
}

}  // namespace

TEST(ConfigUnits, ConvertsThesisUnitsToSi) {
  EXPECT_DOUBLE_EQ(*ofn::core::parse_quantity("33 ft", Dim::kLength), 33 * 0.3048);
  EXPECT_DOUBLE_EQ(*ofn::core::parse_quantity("10 ft/s", Dim::kSpeed), 3.048);
  EXPECT_NEAR(*ofn::core::parse_quantity("1.64 ft/s^2", Dim::kAccel), 0.499872, 1e-9);
  EXPECT_NEAR(*ofn::core::parse_quantity("11500 lbf*ft/s", Dim::kPower), 15591.9, 0.1);
  EXPECT_NEAR(*ofn::core::parse_quantity("18 hp", Dim::kPower), 13422.6, 0.1);
  EXPECT_NEAR(*ofn::core::parse_quantity("40 deg", Dim::kAngle), 0.6981317, 1e-7);
  EXPECT_DOUBLE_EQ(*ofn::core::parse_quantity("55%", Dim::kFraction), 0.55);
  EXPECT_DOUBLE_EQ(*ofn::core::parse_quantity("-2.5", Dim::kLength), -2.5);
  EXPECT_FALSE(ofn::core::parse_quantity("3 furlongs", Dim::kLength));
  EXPECT_FALSE(ofn::core::parse_quantity("10 ft", Dim::kSpeed));  // wrong dimension
  EXPECT_FALSE(ofn::core::parse_quantity("abc", Dim::kNone));
  EXPECT_FALSE(ofn::core::parse_quantity("", Dim::kNone));
}

TEST(ConfigSection, ReadsTypedValuesWithDefaults) {
  const ConfigNode root = ofn::core::parse_yaml(
      "mass: 209 lb\nname: rmax\nflag: true\nn: 7\np: [1, 2, 3 ft]\n", "t.yaml");
  Section s(&root, "");
  EXPECT_NEAR(s.number("mass", 0, Dim::kMass, Range::positive(), ""), 94.8, 0.01);
  EXPECT_EQ(s.string("name", "", ""), "rmax");
  EXPECT_TRUE(s.boolean("flag", false, ""));
  EXPECT_EQ(s.integer("n", 0, 0, 10, ""), 7);
  const Eigen::Vector3d p = s.vec3("p", Eigen::Vector3d::Zero(), Dim::kLength, "");
  EXPECT_DOUBLE_EQ(p.z(), 3 * 0.3048);
  EXPECT_DOUBLE_EQ(s.number("absent", 4.5, Dim::kNone, Range::any(), ""), 4.5);
  EXPECT_NO_THROW(s.finish());
}

TEST(ConfigValidation, UnknownKeyNamesFileLineAndSuggestion) {
  const ConfigNode root = ofn::core::parse_yaml("vehicle:\n  mass: 90\n  masss: 3\n", "s.yaml");
  Section s(&root, "");
  Section v = s.section("vehicle", "");
  v.number("mass", 1, Dim::kMass, Range::positive(), "");
  expect_error([&] { v.finish(); }, {"s.yaml:3", "vehicle.masss", "unknown key", "mass"});
}

TEST(ConfigValidation, WrongTypeIsRejected) {
  const ConfigNode root = ofn::core::parse_yaml("mass: heavy\nflag: 3\nlist: 4\n", "s.yaml");
  Section s(&root, "");
  expect_error([&] { s.number("mass", 1, Dim::kMass, Range::positive(), ""); },
               {"s.yaml:1", "mass", "expected a number", "heavy"});
  expect_error([&] { s.boolean("flag", false, ""); }, {"s.yaml:2", "true or false"});
  expect_error([&] { s.vec3("list", Eigen::Vector3d::Zero(), Dim::kLength, ""); },
               {"s.yaml:3", "list of 3 numbers"});
}

TEST(ConfigValidation, OutOfRangeIsRejected) {
  const ConfigNode root = ofn::core::parse_yaml("mass: -5\nn: 11\nmode: fast\n", "s.yaml");
  Section s(&root, "");
  expect_error([&] { s.number("mass", 1, Dim::kMass, Range::positive(), ""); },
               {"s.yaml:1", "out of range", "(0, 100000]"});
  expect_error([&] { s.integer("n", 0, 0, 10, ""); }, {"s.yaml:2", "out of range"});
  expect_error(
      [&] {
        s.choice("mode", "slow", {"slow", "exact"}, "");
      },
      {"s.yaml:3", "one of slow | exact"});
}

TEST(ConfigValidation, MissingRequiredKeyAndMissingFile) {
  const ConfigNode root = ofn::core::parse_yaml("a: 1\nmesh: nowhere.obj\n", "s.yaml");
  Section s(&root, "");
  expect_error([&] { s.number_req("b", Dim::kNone, Range::any(), ""); }, {"'b'", "missing"});
  expect_error([&] { s.file_path("mesh", true, ""); }, {"s.yaml:2", "mesh", "file not found"});
  expect_error([] { ofn::core::load_yaml_file("/nonexistent/x.yaml"); }, {"file not found"});
}

TEST(ConfigValidation, SyntaxErrorGivesLine) {
  expect_error([] { ofn::core::parse_yaml("a: 1\nb: [1, 2\n", "bad.yaml"); },
               {"bad.yaml:", "YAML syntax error"});
  expect_error([] { ofn::core::parse_yaml("a: 1\na: 2\n", "dup.yaml"); },
               {"dup.yaml:2", "duplicate key"});
  expect_error([] { ofn::core::parse_yaml(std::string(200, '[') + std::string(200, ']'), "d"); },
               {"nesting deeper"});
}

TEST(ConfigCompose, ExtendsAndIncludeMergeInOrder) {
  const fs::path d = temp_dir("compose");
  write(d / "base.yaml", "run: {duration: 10, seed: 1}\nvehicle: {model: point_mass}\n");
  write(d / "veh.yaml", "mass: 90\ntau: 0.5\n");
  write(d / "child.yaml",
        "extends: base.yaml\nrun: {seed: 7}\nvehicle:\n  include: veh.yaml\n  tau: 0.2\n");
  ConfigNode root = ofn::core::load_yaml_file(d / "child.yaml");
  Section s(&root, "");
  Section run = s.section("run", "");
  EXPECT_EQ(run.number("duration", 0, Dim::kTime, Range::any(), ""), 10);
  EXPECT_EQ(run.integer("seed", 0, 0, 100, ""), 7);
  Section veh = s.section("vehicle", "");
  EXPECT_EQ(veh.number("mass", 0, Dim::kMass, Range::any(), ""), 90);
  EXPECT_EQ(veh.number("tau", 0, Dim::kTime, Range::any(), ""), 0.2);
  EXPECT_EQ(veh.string("model", "", ""), "point_mass");
}

TEST(ConfigCompose, IncludeCycleIsAnError) {
  const fs::path d = temp_dir("cycle");
  write(d / "a.yaml", "extends: b.yaml\nx: 1\n");
  write(d / "b.yaml", "extends: a.yaml\ny: 1\n");
  expect_error([&] { ofn::core::load_yaml_file(d / "a.yaml"); }, {"cycle"});
}

TEST(ConfigOverride, SetsNestedKeysListsAndIndices) {
  ConfigNode root =
      ofn::core::parse_yaml("guidance: {sensor_range: 200}\nwp: [[0,0,1],[5,0,1]]\n", "s.yaml");
  ofn::core::apply_override(root, "guidance.sensor_range=60 ft");
  ofn::core::apply_override(root, "vehicle.mass=95");
  ofn::core::apply_override(root, "wp.1.0=7");
  ofn::core::apply_override(root, "extra=[1, 2]");
  Section s(&root, "");
  EXPECT_NEAR(s.section("guidance", "").number("sensor_range", 0, Dim::kLength, Range::any(), ""),
              18.288, 1e-9);
  EXPECT_EQ(s.section("vehicle", "").number("mass", 0, Dim::kMass, Range::any(), ""), 95);
  EXPECT_EQ(s.vec3_list("wp", Dim::kLength, 1, "")[1].x(), 7);
  EXPECT_EQ(s.numbers("extra", {}, Dim::kNone, Range::any(), 0, 9, "").size(), 2u);
  expect_error([&] { ofn::core::apply_override(root, "novalue"); }, {"KEY=VALUE"});
  expect_error([&] { ofn::core::apply_override(root, "wp.9.0=1"); }, {"out of range"});
  expect_error([&] { ofn::core::apply_override(root, "guidance.sensor_range.x=1"); },
               {"below a scalar"});
  // A bad override value is reported against the override, not a file line.
  ofn::core::apply_override(root, "vehicle.mass=heavy");
  Section s2(&root, "");
  expect_error([&] { s2.section("vehicle", "").number("mass", 0, Dim::kMass, Range::any(), ""); },
               {"--set vehicle.mass=heavy"});
}

TEST(ConfigYaml, ResolvedTreeRoundTrips) {
  const std::string text =
      "a: 1\nb: \"yes\"\nc: [1, 2, 3]\nd:\n  - {x: 1, y: [1, 2]}\n  - name: \"a: b\"\n"
      "e: {}\nf: \"\"\ng: -3.5\nh: [[0, 0, 1], [2, 3, 4]]\n";
  const ConfigNode root = ofn::core::parse_yaml(text, "r.yaml");
  const std::string once = root.to_yaml();
  const ConfigNode again = ofn::core::parse_yaml(once, "r2.yaml");
  EXPECT_EQ(once, again.to_yaml());
  Section s(&again, "");
  EXPECT_EQ(s.string("b", "", ""), "yes");
  EXPECT_EQ(s.sections("d", "")[1].string("name", "", ""), "a: b");
  EXPECT_EQ(s.string("f", "x", ""), "");
}

// yaml-cpp decodes the escapes "\N" (NEL) and "\_" (no-break space) to the single bytes 0x85 and
// 0xA0, not to UTF-8; the tree holds UTF-8, as it does for every other escape (found by
// fuzz_sweep_spec: a listed "\_" made plan.json unwritable). The resolved scenario reads back the
// same.
TEST(ConfigYaml, EscapesDecodeToUtf8InValuesAndKeys) {
  const std::string text = "a: \"x\\_y\"\nb: \"p\\Nq\"\n\"k\\_\": [\"\\L\", \"\\P\", \"\\xA0\"]\n";
  const ConfigNode root = ofn::core::parse_yaml(text, "esc.yaml");
  EXPECT_EQ(root.find("a")->text(), "x\xC2\xA0y");
  EXPECT_EQ(root.find("b")->text(), "p\xC2\x85q");
  const ConfigNode* k = root.find("k\xC2\xA0");
  ASSERT_NE(k, nullptr);
  ASSERT_EQ(k->items().size(), 3u);
  EXPECT_EQ(k->items()[0].text(), "\xE2\x80\xA8");
  EXPECT_EQ(k->items()[1].text(), "\xE2\x80\xA9");
  EXPECT_EQ(k->items()[2].text(), "\xC2\xA0");  // "\xA0" was UTF-8 already
  const std::string once = root.to_yaml();
  const ConfigNode again = ofn::core::parse_yaml(once, "esc2.yaml");
  EXPECT_EQ(again.find("a")->text(), "x\xC2\xA0y");
  EXPECT_EQ(again.find("b")->text(), "p\xC2\x85q") << once;
  ASSERT_NE(again.find("k\xC2\xA0"), nullptr) << once;
  EXPECT_EQ(again.find("k\xC2\xA0")->items()[0].text(), "\xE2\x80\xA8") << once;
  EXPECT_EQ(once, again.to_yaml());
}

// YAML tags: a tag other than the non-specific "!" and the core schema's str/map/seq on their own
// kind is refused at load with its place; before, it was dropped and a quoted scalar under it
// was taken as plain text (found by fuzz_sweep_spec: `!<!#> "'x"` became the plain 'x in a run's
// override, which --set could not read).
TEST(ConfigYaml, TagsAreReadOnlyWhereTheyMeanWhatTheNodeIs) {
  const ConfigNode ok = ofn::core::parse_yaml(
      "a: !!str 5\nb: ! x\nc: !!map {d: 1}\ne: !!seq [1]\nf: '5'\ng: 5\n", "tags.yaml");
  EXPECT_TRUE(ok.find("a")->quoted());  // !!str: text, as if quoted
  EXPECT_EQ(ok.find("a")->text(), "5");
  EXPECT_TRUE(ok.find("b")->quoted());
  EXPECT_TRUE(ok.find("c")->is_map());
  EXPECT_TRUE(ok.find("e")->is_sequence());
  EXPECT_TRUE(ok.find("f")->quoted());
  EXPECT_FALSE(ok.find("g")->quoted());
  // The resolved form reads back the same: "5" stays text.
  const ConfigNode again = ofn::core::parse_yaml(ok.to_yaml(), "tags2.yaml");
  EXPECT_TRUE(again.find("a")->quoted()) << ok.to_yaml();
  auto message_of = [](const std::string& text) -> std::string {
    try {
      ofn::core::parse_yaml(text, "t.yaml");
    } catch (const ofn::core::ConfigError& e) {
      return e.what();
    }
    return "(no error)";
  };
  for (const char* bad : {"a: !<!#> \"'x\"\n", "a: !!int 5\n", "a: !foo x\n", "a: !!map [1]\n",
                          "a: !!seq {b: 1}\n", "!!int 1: x\n", "a:\n  - !!float \"'1\"\n"}) {
    const std::string m = message_of(bad);
    EXPECT_NE(m.find("t.yaml:"), std::string::npos) << bad << " -> " << m;
    EXPECT_NE(m.find("YAML tag '"), std::string::npos) << bad << " -> " << m;
    EXPECT_NE(m.find("is not read by ofnsim"), std::string::npos) << bad << " -> " << m;
  }
  EXPECT_NE(message_of("a:\n  - !!float \"'1\"\n").find("t.yaml:2"), std::string::npos);
}

TEST(Text, Utf8SequenceLengthAcceptsOnlyWellFormedCharacters) {
  using ofn::core::utf8_sequence_length;
  EXPECT_EQ(utf8_sequence_length("a", 0), 1u);
  EXPECT_EQ(utf8_sequence_length("\xC2\xA0", 0), 2u);
  EXPECT_EQ(utf8_sequence_length("\xE6\x85\xB0", 0), 3u);
  EXPECT_EQ(utf8_sequence_length("\xF0\x9F\x98\x80", 0), 4u);
  EXPECT_EQ(utf8_sequence_length("\xE6\x85\xB0", 1), 0u);      // a continuation byte
  EXPECT_EQ(utf8_sequence_length("\xE6\x85", 0), 0u);          // truncated
  EXPECT_EQ(utf8_sequence_length("\xC0\xAF", 0), 0u);          // overlong '/'
  EXPECT_EQ(utf8_sequence_length("\xE0\x80\xAF", 0), 0u);      // overlong, three bytes
  EXPECT_EQ(utf8_sequence_length("\xED\xA0\x80", 0), 0u);      // surrogate U+D800
  EXPECT_EQ(utf8_sequence_length("\xF4\x90\x80\x80", 0), 0u);  // above U+10FFFF
  EXPECT_EQ(utf8_sequence_length("\xFF", 0), 0u);
  EXPECT_EQ(utf8_sequence_length("\xA0", 0), 0u);
}

TEST(ConfigSchema, SchemaModeDocumentsOptionalSections) {
  ofn::core::SchemaRecorder rec;
  Section s = Section::schema(&rec);
  Section v = s.section("vehicle", "the vehicle");
  v.number("mass", 95, Dim::kMass, Range::positive(), "mass");
  ASSERT_EQ(rec.entries().size(), 2u);
  EXPECT_EQ(rec.entries()[1].key, "vehicle.mass");
  EXPECT_NE(rec.markdown().find("number [kg]"), std::string::npos);
}

TEST(Rng, IsDeterministicAndStreamsDiffer) {
  ofn::core::Rng a(42, "lidar.noise"), b(42, "lidar.noise"), c(42, "lidar.dropout");
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.next_u64(), b.next_u64());
  EXPECT_NE(a.next_u64(), c.next_u64());
  // Moments of the normal generator over many samples.
  ofn::core::Rng r(1, "n");
  double sum = 0, sum2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = r.normal();
    sum += x;
    sum2 += x * x;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sum2 / n, 1.0, 0.01);
}

TEST(AtomicFile, UncommittedFileLeavesNothing) {
  const fs::path d = temp_dir("atomic");
  {
    ofn::core::AtomicFile f(d / "summary.json");
    f.write("{}");
  }
  EXPECT_FALSE(fs::exists(d / "summary.json"));
  EXPECT_TRUE(fs::is_empty(d));
  ofn::core::write_file_atomic(d / "x.txt", "hello");
  EXPECT_TRUE(fs::exists(d / "x.txt"));
  EXPECT_THROW(ofn::core::AtomicFile(d / "missing_dir" / "f"), ofn::core::OutputError);
}

TEST(AtomicFile, NeverReplacesUnlessAskedAndNamesTheRealError) {
  const fs::path d = temp_dir("atomic_replace");
  ofn::core::write_file_atomic(d / "a.txt", "first");
  // A second write of the same name is refused unless the caller says it wrote the file.
  try {
    ofn::core::write_file_atomic(d / "a.txt", "second");
    ADD_FAILURE() << "replaced without Replace::kAllowed";
  } catch (const ofn::core::OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("refusing to replace"), std::string::npos) << e.what();
  }
  std::ifstream in(d / "a.txt");
  std::string text;
  std::getline(in, text);
  EXPECT_EQ(text, "first");
  ofn::core::write_file_atomic(d / "a.txt", "second", ofn::core::Replace::kAllowed);
  // A rename that fails reports its own error, not "Success" (issue 16 defect 11).
  fs::create_directories(d / "dir" / "x");
  try {
    ofn::core::write_file_atomic(d / "dir", "data", ofn::core::Replace::kAllowed);
    ADD_FAILURE() << "renamed over a non-empty folder";
  } catch (const ofn::core::OutputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.find("Success"), std::string::npos) << m;
    EXPECT_NE(m.find("Is a directory"), std::string::npos) << m;
  }
  // No temporary file is left by either failure.
  for (const auto& e : fs::directory_iterator(d))
    EXPECT_FALSE(e.path().filename().string().ends_with(".tmp")) << e.path();
}

#include "core/output_dir.h"

TEST(OutputDir, ListsWhatItWritesAndRemovesOnlyThat) {
  using ofn::core::OutputDir;
  const fs::path d = temp_dir("output_dir");
  fs::remove_all(d);
  {
    OutputDir o = OutputDir::open(d, "run", OutputDir::Foreign::kRefuse);
    o.remove_previous();
    o.write("a.txt", "a");
    o.make_subdir("sub");
    o.write("sub/b.txt", "b");
  }
  std::ofstream(d / "mine.txt") << "user";
  std::ofstream(d / "sub" / "mine.txt") << "user";
  {
    // Another tool's part of the manifest is kept when this one writes.
    OutputDir r = OutputDir::open(d, "render", OutputDir::Foreign::kRefuse);
    r.write("r.png", "png");
  }
  {
    OutputDir o = OutputDir::open(d, "run", OutputDir::Foreign::kRefuse);
    EXPECT_TRUE(o.listed("a.txt"));
    EXPECT_TRUE(o.listed("r.png"));
    o.remove_previous();
    EXPECT_FALSE(fs::exists(d / "a.txt"));
    EXPECT_FALSE(fs::exists(d / "sub" / "b.txt"));
    EXPECT_TRUE(fs::exists(d / "sub" / "mine.txt"));  // so sub/ stays
    EXPECT_TRUE(fs::exists(d / "mine.txt"));
    EXPECT_TRUE(fs::exists(d / "r.png"));  // the render's, not the run's
    // A name not listed is not replaced.
    EXPECT_THROW(o.write("mine.txt", "x"), ofn::core::OutputError);
  }
  // A foreign non-empty folder is refused (bad input), an empty one is not.
  const fs::path f = temp_dir("output_dir_foreign");
  fs::remove_all(f);
  fs::create_directories(f);
  EXPECT_NO_THROW(OutputDir::open(f, "run", OutputDir::Foreign::kRefuse));
  std::ofstream(f / "x") << "x";
  fs::remove(f / OutputDir::kManifestName);
  EXPECT_THROW(OutputDir::open(f, "run", OutputDir::Foreign::kRefuse), ofn::core::ConfigError);
  EXPECT_NO_THROW(OutputDir::open(f, "run", OutputDir::Foreign::kAllow));
  // A folder whose first manifest was being written when its process was killed (SIGKILL between
  // the temporary file and the rename) holds only that temporary file: it is ofnsim's.
  const fs::path k = temp_dir("output_dir_killed");
  fs::remove_all(k);
  fs::create_directories(k);
  // The temporary name is "." + the manifest's name (itself hidden) + ".XXXXXXXX.tmp".
  const std::string tmp = std::string(".") + OutputDir::kManifestName + ".0a1b2c3d.tmp";
  std::ofstream(k / tmp) << "{\"ofnsim_m";
  EXPECT_TRUE(OutputDir::is_ours_or_empty(k));
  EXPECT_NO_THROW(OutputDir::open(k, "sweep", OutputDir::Foreign::kRefuse).remove_previous());
  EXPECT_TRUE(fs::exists(k / tmp));  // not ours to delete
  // Names that only look like it are other files.
  for (const char* other :
       {"..ofnsim-manifest.json.0A1B2C3D.tmp", "..ofnsim-manifest.json.0a1b.tmp",
        ".run.log.0a1b2c3d.tmp", ".ofnsim-manifest.json.0a1b2c3d.tmp"}) {
    const fs::path o = temp_dir("output_dir_lookalike");
    fs::remove_all(o);
    fs::create_directories(o);
    std::ofstream(o / other) << "x";
    EXPECT_FALSE(OutputDir::is_ours_or_empty(o)) << other;
  }
  EXPECT_TRUE(ofn::core::is_temp_name_for(".a.json.deadbeef.tmp", "a.json"));
  EXPECT_FALSE(ofn::core::is_temp_name_for(".a.json.deadbeef.tmpx", "a.json"));
  EXPECT_FALSE(ofn::core::is_temp_name_for(".b.json.deadbeef.tmp", "a.json"));
  // A claim lists a name on disk before its file exists (a kill after the file is placed then
  // leaves it listed); a name taken by a file ofnsim did not write is refused; unclaim takes a
  // claim back.
  {
    auto read_text = [](const fs::path& p) {
      std::ifstream in(p);
      return std::string(std::istreambuf_iterator<char>(in), {});
    };
    const fs::path c = temp_dir("output_dir_claim");
    fs::remove_all(c);
    OutputDir o = OutputDir::open(c, "run", OutputDir::Foreign::kRefuse);
    EXPECT_TRUE(o.claim("later.csv"));
    EXPECT_FALSE(fs::exists(c / "later.csv"));
    EXPECT_NE(read_text(c / OutputDir::kManifestName).find("later.csv"), std::string::npos);
    std::ofstream(c / "users.csv") << "user";
    EXPECT_FALSE(o.claim("users.csv"));
    EXPECT_FALSE(o.claim_all({"new.csv", "users.csv"}));
    EXPECT_FALSE(o.listed("new.csv"));  // all or nothing
    EXPECT_FALSE(o.claim("../x.csv"));
    o.unclaim("later.csv");
    EXPECT_FALSE(o.listed("later.csv"));
    EXPECT_EQ(read_text(c / OutputDir::kManifestName).find("later.csv"), std::string::npos);
    // A committed file is listed, and replacing it later is allowed.
    o.write("out.csv", "1");
    o.write("out.csv", "2");
    EXPECT_EQ(read_text(c / "out.csv"), "2");
    // A file that appears under a name after create() and before commit() is not replaced, and
    // the name does not stay listed.
    ofn::core::OutputFile f = o.create("raced.csv");
    f.write("ours");
    std::ofstream(c / "raced.csv") << "theirs";
    EXPECT_THROW(f.commit(), ofn::core::OutputError);
    EXPECT_EQ(read_text(c / "raced.csv"), "theirs");
    EXPECT_FALSE(o.listed("raced.csv"));
  }
  // Manifest entries that leave the folder are ignored.
  EXPECT_FALSE(ofn::core::is_safe_relative("../x"));
  EXPECT_FALSE(ofn::core::is_safe_relative("/etc/passwd"));
  EXPECT_FALSE(ofn::core::is_safe_relative("a/../../x"));
  EXPECT_FALSE(ofn::core::is_safe_relative("a//b"));
  EXPECT_TRUE(ofn::core::is_safe_relative("guidance/grid.csv"));
  EXPECT_TRUE(ofn::core::is_safe_relative("guidance/"));
  std::ofstream(f / OutputDir::kManifestName)
      << R"({"ofnsim_manifest": 1, "written": {"run": ["../outside", "x"]}})";
  std::ofstream(f.parent_path() / "outside") << "keep";
  {
    OutputDir o = OutputDir::open(f, "run", OutputDir::Foreign::kRefuse);
    o.remove_previous();
  }
  EXPECT_TRUE(fs::exists(f.parent_path() / "outside"));
  EXPECT_FALSE(fs::exists(f / "x"));
  fs::remove(f.parent_path() / "outside");
}

#include "core/sha256.h"

TEST(Sha256, MatchesFipsTestVectors) {
  EXPECT_EQ(ofn::core::sha256_hex(""),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(ofn::core::sha256_hex("abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(ofn::core::sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

namespace {

// Assigning a node from a node inside it (a map value or a sequence item, by copy or by move)
// keeps the source's value: the member-wise default freed the source while it was copied (heap
// use after free under ASan, a SEGV under UBSan; fuzz_scenario found it twice: `scene:` and
// `vehicle.file:` naming a file whose value is nested under the same key).
TEST(ConfigNode, AssignmentFromANodeInsideItKeepsTheValue) {
  using ofn::core::ConfigNode;
  const std::string text =
      "vehicle:\n  mass: 3 kg\n  rotor: {radius: 1.5 m, blades: [2, 3]}\n  list: [a, b, c]\nx: 1\n";
  for (int mode = 0; mode < 4; ++mode) {
    ConfigNode n = ofn::core::parse_yaml(text, "t.yaml");
    ConfigNode* inner = n.find("vehicle");
    ASSERT_NE(inner, nullptr);
    switch (mode) {
      case 0:
        n = *inner;
        break;
      case 1:
        n = std::move(*inner);
        break;
      case 2:
        n = *inner->find("list");
        break;
      default:
        n = std::move(inner->find("list")->items()[1]);
        break;
    }
    if (mode < 2) {
      ASSERT_TRUE(n.is_map()) << mode;
      EXPECT_EQ(n.find("mass")->text(), "3 kg");
      EXPECT_EQ(n.find("rotor")->find("blades")->items()[1].text(), "3");
      EXPECT_EQ(n.find("list")->items().size(), 3u);
      EXPECT_EQ(n.find("x"), nullptr);
    } else if (mode == 2) {
      ASSERT_TRUE(n.is_sequence());
      EXPECT_EQ(n.items()[2].text(), "c");
    } else {
      ASSERT_TRUE(n.is_scalar());
      EXPECT_EQ(n.text(), "b");
    }
  }
  // Self-assignment is a no-op.
  ConfigNode s = ofn::core::parse_yaml("a: [1, 2]\n", "s.yaml");
  const ConfigNode& alias = s;
  s = alias;
  EXPECT_EQ(s.find("a")->items().size(), 2u);
}

}  // namespace

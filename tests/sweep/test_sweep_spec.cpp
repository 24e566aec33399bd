// Sweep specs: grid and zip expansion, ranges with units, seeded samples, and every class of
// spec error (file, line, key, what was expected). One process is started here: the sbatch
// script, by /bin/sh through core::run_process, to show that hostile names stay text.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "core/process.h"
#include "sim/app/sweep.h"
#include "sweep_test_support.h"

namespace fs = std::filesystem;
using ofn::app::load_sweep_spec;
using ofn::app::SweepPlan;
using ofn::test::fresh_dir;
using ofn::test::write_spec;

namespace {

SweepPlan plan_of(const std::string& name, const std::string& body) {
  return load_sweep_spec(write_spec(fresh_dir(name), body));
}

std::vector<double> column(const SweepPlan& p, const std::string& col) {
  std::vector<double> v;
  for (const auto& r : p.runs) v.push_back(r.params.at(col).get<double>());
  return v;
}

}  // namespace

TEST(SweepSpec, GridGivesEveryCombinationWithTheLastParameterFastest) {
  const SweepPlan p = plan_of("grid", R"(set: [run.record_wall_time=false]
parameters:
  - {key: guidance.cruise_speed, values: [1 m/s, 2 m/s, 3 m/s]}
  - {key: run.seed, values: [7, 8]}
)");
  ASSERT_EQ(p.runs.size(), 6u);
  ASSERT_EQ(p.params.size(), 2u);
  EXPECT_EQ(p.params[0].column, "guidance.cruise_speed_mps");
  EXPECT_EQ(p.params[1].column, "run.seed");  // a bare integer: no unit
  const double speeds[] = {1, 1, 2, 2, 3, 3};
  const double seeds[] = {7, 8, 7, 8, 7, 8};
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(p.runs[i].id, std::string("000") + std::to_string(i));
    EXPECT_DOUBLE_EQ(p.runs[i].params["guidance.cruise_speed_mps"].get<double>(), speeds[i]);
    EXPECT_DOUBLE_EQ(p.runs[i].params["run.seed"].get<double>(), seeds[i]);
    // Fixed overrides first, then one per parameter, values passed as written.
    ASSERT_EQ(p.runs[i].sets.size(), 3u);
    EXPECT_EQ(p.runs[i].sets[0], "run.record_wall_time=false");
    EXPECT_EQ(p.runs[i].sets[1],
              "guidance.cruise_speed=" + std::to_string(static_cast<int>(speeds[i])) + " m/s");
  }
  EXPECT_EQ(p.runs[0].sets[2], "run.seed=7");
  EXPECT_EQ(p.base, ofn::test::process_tmp() / "sweep_grid" / "base.yaml");
}

TEST(SweepSpec, ZipPairsTheIthValuesAndRejectsListsOfUnequalLength) {
  const SweepPlan p = plan_of("zip", R"(combine: zip
parameters:
  - {key: guidance.cruise_speed, values: [1, 2, 3]}
  - {key: vehicle.max_speed_horizontal, range: {start: 10 m/s, stop: 30 m/s, step: 10 m/s}}
)");
  ASSERT_EQ(p.runs.size(), 3u);
  EXPECT_EQ(column(p, "guidance.cruise_speed"), (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(column(p, "vehicle.max_speed_horizontal_mps"), (std::vector<double>{10, 20, 30}));
  EXPECT_EQ(p.runs[2].sets[1], "vehicle.max_speed_horizontal=30 m/s");
  try {
    plan_of("zip_bad", R"(combine: zip
parameters:
  - {key: guidance.cruise_speed, values: [1, 2, 3]}
  - {key: run.seed, values: [1, 2]}
)");
    FAIL() << "unequal zip accepted";
  } catch (const ofn::core::ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("spec.yaml:5"), std::string::npos) << m;
    EXPECT_NE(m.find("equal length"), std::string::npos) << m;
    EXPECT_NE(m.find("guidance.cruise_speed' has 3"), std::string::npos) << m;
    EXPECT_NE(m.find("run.seed' has 2"), std::string::npos) << m;
  }
}

TEST(SweepSpec, RangesConvertUnitsToSiIncludeTheStopAndCount) {
  const SweepPlan p = plan_of("range", R"(parameters:
  - {key: guidance.cruise_speed, range: {start: 5 ft/s, stop: 15 ft/s, step: 5 ft/s}}
)");
  ASSERT_EQ(p.runs.size(), 3u);
  const auto v = column(p, "guidance.cruise_speed_mps");
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(v[i], 0.3048 * 5 * (i + 1), 1e-12);
  // Computed values are passed in SI with their SI unit, so the run checks the dimension.
  EXPECT_EQ(p.runs[0].sets[0], "guidance.cruise_speed=1.524 m/s");

  // 0 to 1 by 0.1: eleven values; the stop is included although 10 * 0.1 != 1 in binary.
  const SweepPlan q = plan_of("range_tenths", R"(parameters:
  - {key: x.y, range: {start: 0, stop: 1, step: 0.1}}
)");
  const auto t = column(q, "x.y");
  ASSERT_EQ(t.size(), 11u);
  EXPECT_EQ(t[3], 0.3);  // printed and read back: no 0.30000000000000004
  EXPECT_EQ(t.back(), 1.0);
  EXPECT_EQ(q.runs[3].sets[0], "x.y=0.3");

  // Downwards with a negative step, and evenly spaced by count (with `unit` for bare numbers).
  const SweepPlan r = plan_of("range_count", R"(parameters:
  - {key: a.b, range: {start: 3 m, stop: 1 m, step: -1 m}}
  - {key: c.d, unit: ft, range: {start: 0, stop: 30, count: 4}}
)");
  ASSERT_EQ(r.runs.size(), 12u);
  EXPECT_EQ(r.params[1].column, "c.d_m");
  std::set<double> ab, cd;
  for (const auto& run : r.runs) {
    ab.insert(run.params["a.b_m"].get<double>());
    cd.insert(run.params["c.d_m"].get<double>());
  }
  EXPECT_EQ(ab, (std::set<double>{1, 2, 3}));
  ASSERT_EQ(cd.size(), 4u);
  EXPECT_NEAR(*cd.rbegin(), 30 * 0.3048, 1e-12);
  EXPECT_NEAR(*std::next(cd.begin()), 10 * 0.3048, 1e-12);
}

TEST(SweepSpec, UnitAppliesToBareNumbersAndStringsAndCollectionsPassThrough) {
  const SweepPlan p = plan_of("unit", R"(parameters:
  - {key: guidance.cruise_speed, unit: ft/s, values: [5, 10, 3 m/s]}
  - {key: vehicle.model, values: [point_mass, "rmax"]}
  - {key: mission.waypoints, values: [[[0, 0, 10], [50 ft, 0, 10]]]}
)");
  ASSERT_EQ(p.runs.size(), 6u);
  EXPECT_EQ(p.runs[0].sets[0], "guidance.cruise_speed=5 ft/s");
  EXPECT_NEAR(p.runs[0].params["guidance.cruise_speed_mps"].get<double>(), 1.524, 1e-12);
  EXPECT_EQ(p.runs[4].sets[0], "guidance.cruise_speed=3 m/s");
  EXPECT_EQ(p.runs[0].sets[1], "vehicle.model=point_mass");
  EXPECT_EQ(p.runs[1].sets[1], "vehicle.model=\"rmax\"");
  EXPECT_EQ(p.runs[1].params["vehicle.model"], "rmax");
  EXPECT_EQ(p.runs[0].sets[2], "mission.waypoints=[[0, 0, 10], [50 ft, 0, 10]]");
}

// Control characters in a quoted value reach the run as YAML escapes: a raw NUL made the
// override unreadable (found by fuzz_sweep_spec), a raw newline was folded into a space.
TEST(SweepSpec, ControlCharactersInAQuotedValueAreEscapedInTheOverride) {
  const SweepPlan p = plan_of("control", R"(parameters:
  - {key: guidance.note, values: ["a\x00b", "line\nbreak", "tab\tq\"x"]}
)");
  ASSERT_EQ(p.runs.size(), 3u);
  EXPECT_EQ(p.runs[0].sets[0], "guidance.note=\"a\\x00b\"");
  EXPECT_EQ(p.runs[1].sets[0], "guidance.note=\"line\\x0abreak\"");
  EXPECT_EQ(p.runs[2].sets[0], "guidance.note=\"tab\\x09q\\\"x\"");
  for (std::size_t i = 0; i < p.runs.size(); ++i) {
    ofn::core::ConfigNode tree = ofn::core::ConfigNode::map({});
    ASSERT_NO_THROW(ofn::core::apply_override(tree, p.runs[i].sets[0])) << p.runs[i].sets[0];
    EXPECT_EQ(tree.find("guidance")->find("note")->text(), p.runs[i].params["guidance.note"])
        << p.runs[i].sets[0];
  }
}

// A quoted map key inside a collection value reaches the override without its quotes: its
// control characters are escaped there too (found by fuzz_sweep_spec: a NUL in such a key made
// every run's override unreadable).
TEST(SweepSpec, ControlCharactersInAQuotedKeyOfACollectionAreEscapedInTheOverride) {
  const SweepPlan p = plan_of("control_key", R"(parameters:
  - {key: guidance.note, values: [{"k\x00y": 1, "t\x1bz": [2]}]}
)");
  ASSERT_EQ(p.runs.size(), 1u);
  EXPECT_EQ(p.runs[0].sets[0], "guidance.note={\"k\\x00y\": 1, \"t\\x1bz\": [2]}");
  ofn::core::ConfigNode tree = ofn::core::ConfigNode::map({});
  ASSERT_NO_THROW(ofn::core::apply_override(tree, p.runs[0].sets[0])) << p.runs[0].sets[0];
  const ofn::core::ConfigNode* note = tree.find("guidance")->find("note");
  ASSERT_NE(note, nullptr);
  ASSERT_NE(note->find(std::string("k\0y", 3)), nullptr);
  EXPECT_EQ(note->find(std::string("k\0y", 3))->text(), "1");
  ASSERT_NE(note->find("t\x1bz"), nullptr);
}

// YAML's Unicode line breaks (NEL, LS, PS) in a quoted key or value of a collection are written
// as escapes: raw, NEL ended the flow map (found by fuzz_sweep_spec, minimised to
// `values: [{"\N"}]`: "end of map flow not found" in every run's override). NEL is UTF-8 in the
// tree whether the spec wrote "\N" or "\x85" (the YAML reader re-encodes yaml-cpp's single byte),
// and is written back as \x85.
TEST(SweepSpec, UnicodeLineBreaksInACollectionAreEscapedInTheOverride) {
  const std::string nel_key = "a\xC2\x85" + std::string("b"),
                    ls = "c\xE2\x80\xA8" + std::string("d"),
                    ps = "f\xE2\x80\xA9" + std::string("g"),
                    nel_utf8 = "u\xC2\x85" + std::string("v");
  const SweepPlan p = plan_of("unicode_breaks", R"(parameters:
  - {key: guidance.note, values: [{"a\Nb": "c\Ld", "e": ["f\Pg", "u\x85v"]}]}
)");
  ASSERT_EQ(p.runs.size(), 1u);
  EXPECT_EQ(p.runs[0].sets[0], R"(guidance.note={"a\x85b": "c\Ld", e: ["f\Pg", "u\x85v"]})");
  ofn::core::ConfigNode tree = ofn::core::ConfigNode::map({});
  ASSERT_NO_THROW(ofn::core::apply_override(tree, p.runs[0].sets[0])) << p.runs[0].sets[0];
  const ofn::core::ConfigNode* note = tree.find("guidance")->find("note");
  ASSERT_NE(note, nullptr);
  ASSERT_NE(note->find(nel_key), nullptr);
  EXPECT_EQ(note->find(nel_key)->text(), ls);
  ASSERT_EQ(note->find("e")->items().size(), 2u);
  EXPECT_EQ(note->find("e")->items()[0].text(), ps);
  EXPECT_EQ(note->find("e")->items()[1].text(), nel_utf8);
  // A 0x85 inside a UTF-8 character (U+6170, E6 85 B0) is not a line break: written as it is.
  const SweepPlan q = plan_of("unicode_continuation",
                              "parameters:\n"
                              "  - {key: guidance.note, values: "
                              "[[\"x\xE6\x85\xB0y\", \"k\"]]}\n");
  ASSERT_EQ(q.runs.size(), 1u);
  EXPECT_EQ(q.runs[0].sets[0], "guidance.note=[\"x\xE6\x85\xB0y\", \"k\"]");
}

// A "\_" (no-break space) in a listed value: yaml-cpp decoded it to the single byte 0xA0, so the
// spec was accepted and plan.json could not be written, "invalid UTF-8 byte" (found by
// fuzz_sweep_spec). The tree holds UTF-8; the plan is written, and the override reads back.
TEST(SweepSpec, ANoBreakSpaceEscapeInAListedValueGivesAWritablePlan) {
  const SweepPlan p = plan_of("nbsp", R"(parameters:
  - {key: guidance.note, values: ["a\_b", [{"\_": "\N"}]]}
)");
  ASSERT_EQ(p.runs.size(), 2u);
  std::string dumped;
  ASSERT_NO_THROW(dumped = ofn::app::plan_to_json(p).dump());
  EXPECT_NE(dumped.find("a\xC2\xA0"
                        "b"),
            std::string::npos)
      << dumped;
  for (const auto& run : p.runs) {
    ofn::core::ConfigNode tree = ofn::core::ConfigNode::map({});
    ASSERT_NO_THROW(ofn::core::apply_override(tree, run.sets[0])) << run.sets[0];
  }
  ofn::core::ConfigNode tree = ofn::core::ConfigNode::map({});
  ofn::core::apply_override(tree, p.runs[1].sets[0]);
  const ofn::core::ConfigNode* note = tree.find("guidance")->find("note");
  ASSERT_EQ(note->items().size(), 1u);
  ASSERT_NE(note->items()[0].find("\xC2\xA0"), nullptr) << p.runs[1].sets[0];
  EXPECT_EQ(note->items()[0].find("\xC2\xA0")->text(), "\xC2\x85");
}

// A tagged quoted value (found by fuzz_sweep_spec, 2026-12-24: `!<!#> "'RMAX ..."` was accepted,
// its text taken as plain, and the run's override `0='RMAX ...` refused by --set, "illegal EOF
// in scalar"). The spec is refused at load, naming the file and line; `!!str` is text.
TEST(SweepSpec, ATaggedValueIsRefusedAtLoadUnlessItIsAStrTag) {
  try {
    plan_of("tagged", "parameters:\n  - key: guidance.note\n    values: [1, !<!#> \"'x y\"]\n");
    FAIL() << "a tagged value was accepted";
  } catch (const ofn::core::ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("spec.yaml:4:"), std::string::npos) << m;  // write_spec adds a base line
    EXPECT_NE(m.find("YAML tag '!#'"), std::string::npos) << m;
  }
  const SweepPlan p = plan_of(
      "str_tag", "parameters:\n  - {key: guidance.note, values: [!!str \"'x\", !!str 5]}\n");
  ASSERT_EQ(p.runs.size(), 2u);
  for (const auto& run : p.runs) {
    ofn::core::ConfigNode tree = ofn::core::ConfigNode::map({});
    ASSERT_NO_THROW(ofn::core::apply_override(tree, run.sets[0])) << run.sets[0];
  }
  ofn::core::ConfigNode tree = ofn::core::ConfigNode::map({});
  ofn::core::apply_override(tree, p.runs[0].sets[0]);
  EXPECT_EQ(tree.find("guidance")->find("note")->text(), "'x") << p.runs[0].sets[0];
}

// A quoted key that YAML reads as null when plain ("~", "null", ...) stays quoted in the override
// (found by fuzz_sweep_spec: a key "~" was written plain and every run's override was refused).
TEST(SweepSpec, AKeyThatReadsAsNullWhenPlainIsQuotedInTheOverride) {
  const SweepPlan p = plan_of("null_key", R"(parameters:
  - {key: guidance.note, values: [{"~": 1, "null": 2, "NULL": 3, "Null": 4, nil: 5}]}
)");
  ASSERT_EQ(p.runs.size(), 1u);
  EXPECT_EQ(p.runs[0].sets[0],
            R"(guidance.note={"~": 1, "null": 2, "NULL": 3, "Null": 4, nil: 5})");
  ofn::core::ConfigNode tree = ofn::core::ConfigNode::map({});
  ASSERT_NO_THROW(ofn::core::apply_override(tree, p.runs[0].sets[0])) << p.runs[0].sets[0];
  const ofn::core::ConfigNode* note = tree.find("guidance")->find("note");
  ASSERT_NE(note, nullptr);
  for (const char* k : {"~", "null", "NULL", "Null", "nil"}) EXPECT_NE(note->find(k), nullptr) << k;
}

// A key of a collection value that starts with "- " (or is "-") is quoted in the override:
// plain, `{- x: 1}` is a sequence entry inside a map and every run's override was unreadable
// (found by fuzz_sweep_spec, session 34). "-y" and "-5" stay plain.
TEST(SweepSpec, AKeyStartingWithADashAndASpaceIsQuotedInTheOverride) {
  const SweepPlan p = plan_of("dash_key", R"(parameters:
  - {key: guidance.note, values: [{"- x": 1, "-": 2, "-y": 3, "-5": 4}]}
)");
  ASSERT_EQ(p.runs.size(), 1u);
  EXPECT_EQ(p.runs[0].sets[0], R"(guidance.note={"- x": 1, "-": 2, -y: 3, -5: 4})");
  ofn::core::ConfigNode tree = ofn::core::ConfigNode::map({});
  ASSERT_NO_THROW(ofn::core::apply_override(tree, p.runs[0].sets[0])) << p.runs[0].sets[0];
  const ofn::core::ConfigNode* note = tree.find("guidance")->find("note");
  ASSERT_NE(note, nullptr);
  for (const char* k : {"- x", "-", "-y", "-5"}) EXPECT_NE(note->find(k), nullptr) << k;
}

// YAML limits an implicit key to 1024 characters: a longer key of a collection value (an explicit
// `? KEY` in the spec) is written as an explicit key in the override (found by fuzz_sweep_spec:
// a 1,050-character quoted key made every run's override unreadable).
TEST(SweepSpec, AKeyLongerThanYamlsImplicitKeyLimitIsWrittenExplicitInTheOverride) {
  const std::string long_key(1100, 'k'), short_key(900, 's');
  const SweepPlan p = plan_of("long_key", "parameters:\n  - {key: guidance.note, values: [{? \"" +
                                              long_key + "\": 1, " + short_key + ": 2}]}\n");
  ASSERT_EQ(p.runs.size(), 1u);
  EXPECT_EQ(p.runs[0].sets[0], "guidance.note={? " + long_key + ": 1, " + short_key + ": 2}");
  ofn::core::ConfigNode tree = ofn::core::ConfigNode::map({});
  ASSERT_NO_THROW(ofn::core::apply_override(tree, p.runs[0].sets[0]));
  const ofn::core::ConfigNode* note = tree.find("guidance")->find("note");
  ASSERT_NE(note, nullptr);
  ASSERT_NE(note->find(long_key), nullptr);
  EXPECT_EQ(note->find(long_key)->text(), "1");
  ASSERT_NE(note->find(short_key), nullptr);
  EXPECT_EQ(note->find(short_key)->text(), "2");
}

// A plain scalar or key of a block collection may hold ',', brackets or braces, which end it in
// the flow text of the override: those are quoted there (found by fuzz_sweep_spec).
TEST(SweepSpec, PlainTextWithFlowIndicatorsInACollectionIsQuotedInTheOverride) {
  const SweepPlan p = plan_of("flow", R"(parameters:
  - key: guidance.list
    values:
      - - a,b
        - x]y
        - 5 ft
      - {"k]": v}
)");
  ASSERT_EQ(p.runs.size(), 2u);
  EXPECT_EQ(p.runs[0].sets[0], "guidance.list=[\"a,b\", \"x]y\", 5 ft]");
  EXPECT_EQ(p.runs[1].sets[0], "guidance.list={\"k]\": v}");
  for (const auto& r : p.runs) {
    ofn::core::ConfigNode tree = ofn::core::ConfigNode::map({});
    EXPECT_NO_THROW(ofn::core::apply_override(tree, r.sets[0])) << r.sets[0];
  }
}

TEST(SweepSpec, NoParametersIsOneRunOfTheBase) {
  const SweepPlan p = plan_of("none", "name: just_base\n");
  ASSERT_EQ(p.runs.size(), 1u);
  EXPECT_TRUE(p.runs[0].sets.empty());
  EXPECT_EQ(p.name, "just_base");
}

// Every class of spec error names the file, the line and the key, and says what was expected.
TEST(SweepSpec, EachClassOfBadSpecNamesFileLineAndKey) {
  struct Bad {
    const char* name;
    const char* body;      // after the `base:` line (line 1)
    const char* expected;  // fragments, separated by '|'
  };
  const Bad cases[] = {
      {"unknown_top", "paramters: []\n", "spec.yaml:2|paramters|unknown key|parameters"},
      {"unknown_param_key", "parameters:\n  - {key: a.b, valeus: [1]}\n",
       "spec.yaml:3|parameters.0|valeus|unknown key"},
      {"no_values", "parameters:\n  - {key: a.b}\n",
       "parameters.0|exactly one of `values` or `range`"},
      {"both", "parameters:\n  - {key: a.b, values: [1], range: {start: 0, stop: 1, step: 1}}\n",
       "parameters.0|exactly one"},
      {"empty_values", "parameters:\n  - {key: a.b, values: []}\n", "spec.yaml:3|non-empty list"},
      {"mixed_dims", "parameters:\n  - {key: a.b, values: [1 m, 2 s]}\n",
       "spec.yaml:3|'2 s' has another dimension"},
      {"range_dims", "parameters:\n  - {key: a.b, range: {start: 0 m, stop: 5 m, step: 1 s}}\n",
       "spec.yaml:3|'1 s' has another dimension"},
      {"zero_step", "parameters:\n  - {key: a.b, range: {start: 0, stop: 5, step: 0}}\n",
       "spec.yaml:3|parameters.0.range.step|non-zero step"},
      {"wrong_sign", "parameters:\n  - {key: a.b, range: {start: 0, stop: 5, step: -1}}\n",
       "parameters.0.range.step|sign"},
      {"step_and_count",
       "parameters:\n  - {key: a.b, range: {start: 0, stop: 5, step: 1, count: 3}}\n",
       "parameters.0.range|exactly one of `step` or `count`"},
      {"no_stop", "parameters:\n  - {key: a.b, range: {start: 0, step: 1}}\n",
       "parameters.0.range.stop|required"},
      {"not_a_number", "parameters:\n  - {key: a.b, range: {start: zero, stop: 5, step: 1}}\n",
       "spec.yaml:3|expected a number|'zero'"},
      {"bad_unit", "parameters:\n  - {key: a.b, unit: furlong, values: [1]}\n",
       "spec.yaml:3|parameters.0.unit|known unit|furlong"},
      {"duplicate", "parameters:\n  - {key: a.b, values: [1]}\n  - {key: a.b, values: [2]}\n",
       "spec.yaml:4|parameters.1.key|given twice"},
      {"bad_key", "parameters:\n  - {key: a..b, values: [1]}\n", "parameters.0.key|dotted"},
      {"overlapping_keys", "parameters:\n  - {key: a, values: [1]}\n  - {key: a.c, values: [2]}\n",
       "spec.yaml:4|parameters.1.key|'a.c' and parameter 'a' overlap"},
      // NaN is written as null in plan.json: a resumed sweep read another plan (fuzz_sweep_spec).
      {"nan_value", "parameters:\n  - {key: a.b, values: [1 m, nan m]}\n",
       "spec.yaml:3|parameters.0|'nan m' is not a finite number"},
      // A NaN end made the count of range values NaN and its conversion to an integer undefined
      // (found by fuzz_sweep_spec under UBSan).
      {"nan_range_stop", "parameters:\n  - {key: a.b, range: {start: 0, stop: nan m, step: 1}}\n",
       "spec.yaml:3|parameters.0|range.stop 'nan m' is not a finite number"},
      {"nan_range_start", "parameters:\n  - {key: a.b, range: {start: nan, stop: 1, count: 3}}\n",
       "spec.yaml:3|parameters.0|range.start 'nan' is not a finite number"},
      // A key --set rejects would fail every run (found by fuzz_sweep_spec).
      {"key_not_a_set_key", "parameters:\n  - {key: 2 m, values: [1]}\n",
       "spec.yaml:3|parameters.0.key|dotted|may only hold letters"},
      {"too_many", "parameters:\n  - {key: a.b, range: {start: 0, stop: 1e9, step: 1}}\n",
       "parameters.0.range.step|more than 100000"},
      {"grid_too_big",
       "parameters:\n  - {key: a.b, range: {start: 1, stop: 1000, step: 1}}\n"
       "  - {key: c.d, range: {start: 1, stop: 1000, step: 1}}\n",
       "combinations|more than 100000"},
      {"bad_combine", "combine: cross\n", "spec.yaml:2|combine|one of grid | zip"},
      {"bad_set", "set: [novalue]\n", "spec.yaml:2|set|KEY=VALUE"},
      {"samples_no_count", "samples: {parameters: [{key: a.b, uniform: [0, 1]}]}\n",
       "samples.count|required"},
      {"samples_no_dist", "samples: {count: 3, parameters: [{key: a.b}]}\n",
       "samples.parameters.0|distribution"},
      {"samples_two_dists",
       "samples: {count: 3, parameters: [{key: a.b, uniform: [0, 1], normal: [0, 1]}]}\n",
       "samples.parameters.0.normal|one distribution"},
      {"uniform_order", "samples: {count: 3, parameters: [{key: a.b, uniform: [1, 0]}]}\n",
       "spec.yaml:2|high > low"},
      {"normal_sigma", "samples: {count: 3, parameters: [{key: a.b, normal: [1, -1]}]}\n",
       "sigma >= 0"},
      {"integer_text", "samples: {count: 3, parameters: [{key: a.b, integer: [1, x]}]}\n",
       "samples.parameters.0.integer|expected an integer"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path spec = write_spec(fresh_dir(std::string("bad_") + c.name), c.body);
    try {
      load_sweep_spec(spec);
      ADD_FAILURE() << "accepted: " << c.body;
    } catch (const ofn::core::ConfigError& e) {
      const std::string m = e.what();
      std::stringstream frags(c.expected);
      for (std::string f; std::getline(frags, f, '|');)
        EXPECT_NE(m.find(f), std::string::npos) << "missing '" << f << "' in: " << m;
    }
  }
  // A base that does not exist.
  const fs::path d = fresh_dir("bad_base");
  ofn::test::write_text(d / "spec.yaml", "base: nowhere.yaml\n");
  try {
    load_sweep_spec(d / "spec.yaml");
    ADD_FAILURE() << "missing base accepted";
  } catch (const ofn::core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("spec.yaml:1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("file not found"), std::string::npos) << e.what();
  }
}

// A fixed `set` key and a parameter key that are the same, or one inside the other: either the
// fixed value is silently replaced in every run, or every run fails ('a.c' set inside a scalar
// 'a'). An error at the `set` entry's line, naming both keys.
TEST(SweepSpec, FixedOverrideOverlappingAParameterIsAnError) {
  struct Bad {
    const char* name;
    const char* body;      // after the `base:` line (line 1)
    const char* expected;  // fragments, separated by '|'
  };
  const Bad cases[] = {
      {"same_key", "set: [run.seed=3]\nparameters:\n  - {key: run.seed, values: [1, 2]}\n",
       "spec.yaml:2|set.0|'run.seed' and parameter 'run.seed' set the same key|either fixed"},
      {"fixed_inside_param",
       "set:\n  - run.record_wall_time=false\n  - wind.speed=3\nparameters:\n"
       "  - {key: wind, values: [{speed: 1}]}\n",
       "spec.yaml:4|set.1|'wind.speed' and parameter 'wind' overlap|either fixed"},
      {"param_inside_fixed",
       "set: ['vehicle={model: rmax}']\nparameters:\n  - {key: vehicle.model, values: [rmax]}\n",
       "spec.yaml:2|set.0|'vehicle' and parameter 'vehicle.model' overlap"},
      {"sampled_param",
       "set: [run.seed=3]\nsamples: {count: 2, parameters: [{key: run.seed, "
       "integer: [1, 9]}]}\n",
       "spec.yaml:2|set.0|'run.seed' and parameter 'run.seed' set the same key"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    try {
      plan_of(std::string("overlap_") + c.name, c.body);
      ADD_FAILURE() << "accepted: " << c.body;
    } catch (const ofn::core::ConfigError& e) {
      const std::string m = e.what();
      std::stringstream frags(c.expected);
      for (std::string f; std::getline(frags, f, '|');)
        EXPECT_NE(m.find(f), std::string::npos) << "missing '" << f << "' in: " << m;
    }
  }
  // Siblings and a key that only starts with the other's text do not overlap.
  const SweepPlan p = plan_of("overlap_none", R"(set: [wind.speed=3, run.seed=1]
parameters:
  - {key: wind.direction, values: [0 deg]}
  - {key: run.seeds, values: [2]}
)");
  ASSERT_EQ(p.runs.size(), 1u);
  EXPECT_EQ(p.runs[0].sets.size(), 4u);
}

TEST(SweepSamples, SameSeedGivesTheSameSamplesAndAnotherSeedOthers) {
  const std::string body = R"(samples:
  count: 50
  seed: SEED
  parameters:
    - {key: wind.speed, uniform: [2 m/s, 6 m/s]}
    - {key: run.seed, integer: [1, 3]}
    - {key: vehicle.model, choice: [point_mass, rmax]}
)";
  auto with_seed = [&](const std::string& name, const std::string& seed) {
    std::string b = body;
    b.replace(b.find("SEED"), 4, seed);
    return plan_of(name, b);
  };
  const SweepPlan a = with_seed("mc_a", "7");
  const SweepPlan a2 = with_seed("mc_a2", "7");
  const SweepPlan b = with_seed("mc_b", "8");
  ASSERT_EQ(a.runs.size(), 50u);
  EXPECT_EQ(a.params[0].column, "wind.speed_mps");
  EXPECT_EQ(a.params[0].source, "sample");
  std::set<long long> ints;
  std::set<std::string> models;
  for (std::size_t i = 0; i < a.runs.size(); ++i) {
    EXPECT_EQ(a.runs[i].sets, a2.runs[i].sets) << i;
    EXPECT_EQ(a.runs[i].params, a2.runs[i].params) << i;
    const double w = a.runs[i].params["wind.speed_mps"].get<double>();
    EXPECT_GE(w, 2.0);
    EXPECT_LT(w, 6.0);
    ints.insert(a.runs[i].params["run.seed"].get<long long>());
    models.insert(a.runs[i].params["vehicle.model"].get<std::string>());
  }
  // Both ends of an integer range are reached (P(missing one in 50 draws) = 2 (2/3)^50 ~ 3e-9).
  EXPECT_EQ(ints, (std::set<long long>{1, 2, 3}));
  EXPECT_EQ(models.size(), 2u);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.runs.size(); ++i)
    differ += a.runs[i].params["wind.speed_mps"] != b.runs[i].params["wind.speed_mps"];
  EXPECT_EQ(differ, 50u);
}

TEST(SweepSamples, EachParameterHasItsOwnStreamSoAddingOneShiftsNoOther) {
  const SweepPlan one = plan_of("mc_one", R"(samples:
  count: 20
  seed: 3
  parameters: [{key: a.x, normal: [10 m, 2 m]}]
)");
  const SweepPlan two = plan_of("mc_two", R"(samples:
  count: 20
  seed: 3
  parameters: [{key: b.y, uniform: [0, 1]}, {key: a.x, normal: [10 m, 2 m]}]
)");
  for (std::size_t i = 0; i < 20; ++i)
    EXPECT_EQ(one.runs[i].params["a.x_m"], two.runs[i].params["a.x_m"]) << i;
}

TEST(SweepSamples, NormalSamplesHaveTheirMeanAndSigma) {
  const SweepPlan p = plan_of("mc_normal", R"(samples:
  count: 4000
  seed: 11
  parameters: [{key: a.x, normal: [10 ft, 2 ft]}]
)");
  double sum = 0, sum2 = 0;
  for (const auto& r : p.runs) {
    const double x = r.params["a.x_m"].get<double>();
    sum += x;
    sum2 += x * x;
  }
  const double n = static_cast<double>(p.runs.size());
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  // Sampling error of the mean is sigma / sqrt(n) = 0.0096 m; of sigma about sigma / sqrt(2n).
  EXPECT_NEAR(mean, 10 * 0.3048, 4 * 0.6096 / std::sqrt(n));
  EXPECT_NEAR(sd, 0.6096, 4 * 0.6096 / std::sqrt(2 * n));
  // Values are passed in SI with their unit.
  EXPECT_NE(p.runs[0].sets[0].find(" m"), std::string::npos) << p.runs[0].sets[0];
}

TEST(SweepSamples, GridTimesSamplesUsesTheSameSamplesAtEveryGridPoint) {
  const SweepPlan p = plan_of("mc_grid", R"(parameters:
  - {key: guidance.cruise_speed, values: [2 m/s, 4 m/s]}
samples:
  count: 3
  parameters: [{key: run.seed, integer: [1, 1000000]}]
)");
  ASSERT_EQ(p.runs.size(), 6u);
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_EQ(p.runs[j].params["guidance.cruise_speed_mps"].get<double>(), 2.0);
    EXPECT_EQ(p.runs[3 + j].params["guidance.cruise_speed_mps"].get<double>(), 4.0);
    EXPECT_EQ(p.runs[j].params["run.seed"], p.runs[3 + j].params["run.seed"]);
  }
  EXPECT_NE(p.runs[0].params["run.seed"], p.runs[1].params["run.seed"]);
}

TEST(SweepSpec, PlanRoundTripsThroughJson) {
  const SweepPlan p = plan_of("plan_json", R"(parameters:
  - {key: guidance.cruise_speed, values: [1 m/s, 2 m/s]}
samples: {count: 2, parameters: [{key: a.b, uniform: [0, 1]}]}
)");
  const auto j = ofn::app::plan_to_json(p);
  const SweepPlan q = ofn::app::plan_from_json(j, "plan.json");
  EXPECT_EQ(ofn::app::plan_to_json(q), j);
  EXPECT_EQ(q.runs.size(), 4u);
  EXPECT_THROW(ofn::app::plan_from_json(nlohmann::ordered_json::object(), "x.json"),
               ofn::core::ConfigError);
}

// Issue 16 defect 4: a newline in a spec's name or in --out became a shell line of the sbatch
// script, and later #SBATCH lines were ignored. Control characters are refused at load, and the
// script holds no value from the user outside shell quotes: run by sh with a stand-in for
// ofnsim, it passes exactly the folders given, however they are spelled.
TEST(SweepSlurmScript, NoValueFromTheUserIsScriptText) {
  const fs::path d = fresh_dir("slurm_script");
  {
    const fs::path spec = write_spec(d, "name: \"a\\nrm -rf x\"\n");
    EXPECT_THROW(load_sweep_spec(spec), ofn::core::ConfigError);
  }
  const fs::path spec =
      write_spec(d, "name: \"it's; $(touch PWNED) `x` \\\"q\\\" #\"\n", "hostile.yaml");
  const SweepPlan plan = load_sweep_spec(spec);
  const fs::path out = d / "out dir 'with' $(quotes) %a %%";
  const fs::path tasks = out / "slurm" / "sub-1.tasks";
  const fs::path args_file = d / "argv.txt";
  // A stand-in for ofnsim that writes its arguments, one per line.
  const fs::path fake = d / "fake ofnsim";
  ofn::test::write_text(fake, "#!/bin/sh\nfor a in \"$@\"; do printf '%s\\n' \"$a\"; done > '" +
                                  args_file.string() + "'\n");
  fs::permissions(fake, fs::perms::owner_all);
  const std::string script = ofn::app::sbatch_script(plan, out, fake.string(), tasks);
  // Every #SBATCH line is a fixed one, and every other line but the last is a comment.
  std::stringstream ss(script);
  std::vector<std::string> lines;
  for (std::string l; std::getline(ss, l);) lines.push_back(l);
  ASSERT_GE(lines.size(), 3u);
  for (std::size_t i = 0; i + 1 < lines.size(); ++i) {
    SCOPED_TRACE(lines[i]);
    ASSERT_EQ(lines[i].front(), '#');
    if (lines[i].rfind("#SBATCH", 0) == 0) {
      EXPECT_TRUE(lines[i] == "#SBATCH --ntasks=1" || lines[i] == "#SBATCH --cpus-per-task=1");
    }
  }
  ofn::test::write_text(d / "job.sh", script);
  // Run as Slurm runs it: by the shell, in the job's folder (where an injected `touch PWNED`
  // would land), with the task id in the environment.
  ofn::core::ProcessOptions po;
  po.working_dir = d.string();
  po.environment = {"SLURM_ARRAY_TASK_ID=3"};
  ASSERT_EQ(ofn::core::run_process({"/bin/sh", "job.sh"}, po), 0);
  EXPECT_FALSE(fs::exists(d / "PWNED"));
  std::ifstream in(args_file);
  std::vector<std::string> argv;
  for (std::string l; std::getline(in, l);) argv.push_back(l);
  const std::vector<std::string> expected = {"sweep",        "--out",  out.string(), "--worker",
                                             tasks.string(), "--task", "3"};
  EXPECT_EQ(argv, expected);
  // The sbatch command line: one argument each, the log pattern's '%' escaped.
  const auto a = ofn::app::sbatch_arguments(plan, out, "sbatch", out / "slurm" / "sub-1.sbatch", 4,
                                            "part x", true);
  EXPECT_EQ(a.front(), "sbatch");
  EXPECT_NE(std::find(a.begin(), a.end(), "--chdir=" + out.string()), a.end());
  EXPECT_NE(std::find(a.begin(), a.end(), "--array=0-3"), a.end());
  EXPECT_NE(std::find(a.begin(), a.end(), "--partition=part x"), a.end());
  EXPECT_NE(std::find(a.begin(), a.end(), "--wait"), a.end());
  const std::string log_opt =
      "--output=" + (d / "out dir 'with' $(quotes) %%a %%%%").string() + "/slurm/sub-1-task-%a.log";
  EXPECT_NE(std::find(a.begin(), a.end(), log_opt), a.end());
  for (const auto& arg : a) {
    if (arg.rfind("--job-name=", 0) == 0) {
      EXPECT_EQ(arg.find_first_not_of(
                    "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_=", 2),
                std::string::npos)
          << arg;
    }
  }
  // --out and --partition with a newline are bad input before anything is written.
  ofn::app::SweepOptions o;
  o.spec = spec.string();
  o.out_dir = (d / "bad\nout").string();
  o.quiet = true;
  EXPECT_THROW(ofn::app::run_sweep(o, nullptr), ofn::core::ConfigError);
  EXPECT_FALSE(fs::exists(d / "bad\nout"));
}

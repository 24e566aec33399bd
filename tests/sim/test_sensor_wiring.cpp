// The kernel's sensor wiring: the LIDAR mount from the vehicle file and its override by the
// scenario, and a LIDAR latency changed by a timed event (docs/sensors.md).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "core/config.h"
#include "sim/app/app.h"
#include "sim/simulation.h"
#include "test_support.h"

namespace fs = std::filesystem;
using ofn::test::fresh_dir;
using ofn::test::read_text;
using ofn::test::write_text;

namespace {

// A guidance plug-in that holds the start position and records, at each step, the step time
// and the points it was given.
struct Recorder {
  struct Step {
    double t = 0.0;
    std::vector<ofn_lidar_point> points;
  };
  std::vector<Step> steps;
};
Recorder* g_rec = nullptr;  // the test owns the instance; one test at a time

void* r_create(const char*, const ofn_guidance_host*, char*, size_t) {
  return g_rec;
}
int r_step(void* self, const ofn_guidance_inputs* in) {
  auto* r = static_cast<Recorder*>(self);
  r->steps.push_back(
      {in->t_s, std::vector<ofn_lidar_point>(in->points, in->points + in->n_points)});
  return OFN_GUIDANCE_OK;
}
int r_sample(void*, double, ofn_command_sample* out) {
  *out = {};
  out->p_W[2] = 10.0;
  out->valid = 1;
  return 0;
}
int r_set(void*, const char*, double) {
  return 1;
}
size_t r_count(void*) {
  return 0;
}
const char* r_name(void*, size_t) {
  return "";
}
void r_values(void*, double*) {}
const char* r_summary(void*) {
  return "{}";
}
const char* r_err(void*) {
  return "";
}
void r_destroy(void*) {}
const ofn_guidance_api kRecorderApi = {OFN_GUIDANCE_ABI_VERSION,
                                       "recorder",
                                       r_create,
                                       r_step,
                                       r_sample,
                                       r_set,
                                       r_count,
                                       r_name,
                                       r_values,
                                       r_summary,
                                       r_err,
                                       r_destroy};

std::vector<ofn::guidance::BuiltinGuidance> builtins_with_recorder() {
  auto b = ofn::app::builtin_guidance();
  b.push_back({"recorder", &kRecorderApi,
               [](ofn::core::Section&) { return nlohmann::json::object(); }, "test"});
  return b;
}

// Hover at (0, 0, 10) heading +x over flat ground, guidance every base step (h = 0.01 s).
const char* kWiringScenario = R"(
scene: {ground: {height: 0 m}}
mission: {start: [0, 0, 10], waypoints: [[100, 0, 10]]}
vehicle: {include: vehicle.yaml}
guidance: {plugin: "builtin:recorder"}
run: {duration: 0.5 s, base_step: 0.01 s, rates: {guidance: 100 Hz, control: 100 Hz, log: 10 Hz}}
)";

// A point-mass vehicle file with a LIDAR mount 2 m below and 1 m ahead of the c.g.
const char* kVehicleFile = R"(model: point_mass
lidar_mount:
  # test mount
  position: [1.0, 0.0, -2.0]
  roll_deg: 90
)";

Recorder run_case(const std::string& name, const std::string& scenario,
                  const std::string& vehicle_file, const std::vector<std::string>& sets = {}) {
  const fs::path dir = fresh_dir(name);
  write_text(dir / "scenario.yaml", scenario);
  write_text(dir / "vehicle.yaml", vehicle_file);
  Recorder rec;
  g_rec = &rec;
  ofn::sim::Simulation s(ofn::sim::load_scenario(dir / "scenario.yaml", sets, std::nullopt, false),
                         builtins_with_recorder());
  s.run(dir / "out", nullptr);
  g_rec = nullptr;
  return rec;
}

std::vector<ofn_lidar_point> all_points(const Recorder& r) {
  std::vector<ofn_lidar_point> out;
  for (const auto& s : r.steps) out.insert(out.end(), s.points.begin(), s.points.end());
  return out;
}

}  // namespace

TEST(KernelLidarMount, VehicleFileMountIsUsed) {
  const Recorder r = run_case(
      "mount_vehicle", std::string(kWiringScenario) + "sensors: {lidar: {}}\n", kVehicleFile);
  const auto pts = all_points(r);
  ASSERT_FALSE(pts.empty());
  for (const auto& p : pts) {
    EXPECT_NEAR(p.origin_W[0], 1.0, 1e-9);
    EXPECT_NEAR(p.origin_W[1], 0.0, 1e-9);
    EXPECT_NEAR(p.origin_W[2], 8.0, 1e-9);
    // roll 90 deg: the scan plane is the body's horizontal x-y plane.
    EXPECT_NEAR(p.point_W[2], 8.0, 1e-9);
  }
}

TEST(KernelLidarMount, ScenarioMountOverridesTheVehicleFileKeyByKey) {
  const Recorder r =
      run_case("mount_override",
               std::string(kWiringScenario) + "sensors: {lidar: {mount: {position: [0, 0, -1]}}}\n",
               kVehicleFile);
  const auto pts = all_points(r);
  ASSERT_FALSE(pts.empty());
  for (const auto& p : pts) {
    EXPECT_NEAR(p.origin_W[0], 0.0, 1e-9);  // position from the scenario
    EXPECT_NEAR(p.origin_W[2], 9.0, 1e-9);
    EXPECT_NEAR(p.point_W[2], 9.0, 1e-9);  // roll_deg 90 still from the vehicle file
  }
  // Overriding the roll too restores the vertical scan: beams below the horizon hit the ground.
  const Recorder v =
      run_case("mount_override2",
               std::string(kWiringScenario) +
                   "sensors: {lidar: {mount: {position: [0, 0, -1], roll_deg: 0}}}\n",
               kVehicleFile);
  const auto vp = all_points(v);
  ASSERT_FALSE(vp.empty());
  EXPECT_TRUE(std::any_of(vp.begin(), vp.end(), [](const ofn_lidar_point& p) {
    return p.hit == 1 && std::abs(p.point_W[2]) < 1e-9;
  }));
}

TEST(KernelLidarMount, NoMountAnywhereKeepsTheDefault) {
  const Recorder r =
      run_case("mount_default", std::string(kWiringScenario) + "sensors: {lidar: {}}\n",
               "model: point_mass\n");
  const auto pts = all_points(r);
  ASSERT_FALSE(pts.empty());
  for (const auto& p : pts) {
    EXPECT_NEAR(p.origin_W[0], 0.0, 1e-9);
    EXPECT_NEAR(p.origin_W[2], 10.0, 1e-9);
  }
}

TEST(KernelLidarMount, BadValueInTheVehicleFileNamesTheVehicleFile) {
  const char* bad = R"(model: point_mass
lidar_mount:
  position: [1.0, 0.0, -2.0]
  yaw_deg: 400
)";
  try {
    run_case("mount_bad", std::string(kWiringScenario) + "sensors: {lidar: {}}\n", bad);
    FAIL() << "expected a ConfigError";
  } catch (const ofn::core::ConfigError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("vehicle.yaml:4"), std::string::npos) << w;
    EXPECT_NE(w.find("vehicle.lidar_mount.yaw_deg"), std::string::npos) << w;
  }
  g_rec = nullptr;
  const char* bad_pos = "model: point_mass\nlidar_mount: {position: [1, 2]}\n";
  try {
    run_case("mount_bad2", std::string(kWiringScenario) + "sensors: {lidar: {}}\n", bad_pos);
    FAIL() << "expected a ConfigError";
  } catch (const ofn::core::ConfigError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("vehicle.yaml:2"), std::string::npos) << w;
    EXPECT_NE(w.find("vehicle.lidar_mount.position"), std::string::npos) << w;
  }
  g_rec = nullptr;
}

// Latency 0.2 s, set to 1.0 s by a timed event at t = 2 s. A scan completed at t_end is
// delivered at the first tick t >= t_end + latency (latency as set when the scan completed;
// FIFO), so the delay between a scan's last beam and the guidance step that receives it is in
// [latency, latency + h).
TEST(KernelLidarLatency, TimedEventChangesTheDelayAtTheEvent) {
  const std::string scenario = std::string(kWiringScenario) + R"(sensors: {lidar: {latency: 0.2 s}}
events:
  - {t: 2 s, set: {sensors.lidar.latency_s: 1.0}}
)";
  const Recorder r =
      run_case("latency_event", scenario, "model: point_mass\n", {"run.duration=4 s"});
  const double h = 0.01;
  int before = 0, after = 0;
  double last_delivery_before_gap = 0.0, first_delivery_after = 1e9;
  for (const auto& s : r.steps) {
    if (s.points.empty()) continue;
    // Group the step's points by scan: a new scan starts where beam time drops.
    std::vector<double> ends;
    for (std::size_t i = 0; i < s.points.size(); ++i)
      if (i + 1 == s.points.size() || s.points[i + 1].t_s < s.points[i].t_s)
        ends.push_back(s.points[i].t_s);
    for (double t_end : ends) {
      const double delay = s.t - t_end;
      if (t_end < 2.0 - 1e-9) {
        ++before;
        EXPECT_GE(delay, 0.2 - 1e-9) << "scan ending at " << t_end;
        EXPECT_LT(delay, 0.2 + h + 1e-9) << "scan ending at " << t_end;
        last_delivery_before_gap = std::max(last_delivery_before_gap, s.t);
      } else {
        ++after;
        EXPECT_GE(delay, 1.0 - 1e-9) << "scan ending at " << t_end;
        EXPECT_LT(delay, 1.0 + h + 1e-9) << "scan ending at " << t_end;
        first_delivery_after = std::min(first_delivery_after, s.t);
      }
    }
  }
  // 12.5 Hz, 221 steps: scan k ends at 0.0243 + 0.08 k s; 25 end before 2 s; 13 more end by
  // 2.99 s and are delivered by the last sensed tick (3.99 s).
  EXPECT_EQ(before, 25);
  EXPECT_EQ(after, 13);
  EXPECT_LT(last_delivery_before_gap, 2.2 + h);
  EXPECT_GE(first_delivery_after, 3.0);

  const fs::path out = ofn::test::test_dir("latency_event") / "out";
  const std::string ev = read_text(out / "events.jsonl");
  std::istringstream in(ev);
  std::string line;
  bool found = false;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line);
    if (j.value("type", "") != "timed_event") continue;
    found = true;
    EXPECT_EQ(j["key"], "sensors.lidar.latency_s");
    EXPECT_EQ(j["value"], 1.0);
    EXPECT_EQ(j["applied"], true);
    EXPECT_EQ(j["tick"], 200);
  }
  EXPECT_TRUE(found) << ev;

  // lidar_hits.csv holds the same scans (hits only: the ground below the horizon), in delivery
  // order; its last scan is the last one delivered by t = 4 s, which ended by 3 s.
  const std::string csv = read_text(out / "lidar_hits.csv");
  ASSERT_EQ(csv.rfind("scan,t_s,angle_rad,layer,range_m,x_m,y_m,z_m,class_index\n", 0), 0u);
  std::istringstream cin(csv);
  std::getline(cin, line);
  int last_scan = -1;
  double max_t = 0.0;
  while (std::getline(cin, line)) {
    std::stringstream ss(line);
    std::string cell;
    std::getline(ss, cell, ',');
    last_scan = std::max(last_scan, std::stoi(cell));
    std::getline(ss, cell, ',');
    max_t = std::max(max_t, std::stod(cell));
    std::string cls = line.substr(line.rfind(',') + 1);
    EXPECT_EQ(cls, "0");  // ground
  }
  EXPECT_EQ(last_scan, before + after - 1);
  EXPECT_LE(max_t, 3.0);
}

TEST(KernelSchema, SchemaListsTheSensorKeys) {
  std::vector<std::string> args = {"ofnsim", "validate", "--schema"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  testing::internal::CaptureStdout();
  const int rc = ofn::app::main_with_args(static_cast<int>(argv.size()), argv.data());
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_EQ(rc, 0);
  for (const char* k : {"sensors.lidar.latency", "sensors.lidar.mount.position",
                        "sensors.lidar.faults.dropout_probability", "sensors.nav.latency",
                        "sensors.nav.position_noise_sigma", "vehicle.lidar_mount.roll_deg"})
    EXPECT_NE(out.find(k), std::string::npos) << k;
}

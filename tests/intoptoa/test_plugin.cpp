#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/config.h"
#include "guidance/intoptoa/plugin.h"
#include "tests/test_tmp.h"

namespace ofn::intoptoa {
namespace {

nlohmann::json context(const nlohmann::json& guidance) {
  return {{"guidance", guidance},
          {"mission",
           {{"start", {0.0, 0.0, 10.0}},
            {"start_yaw", 0.0},
            {"waypoints", {{300.0, 0.0, 10.0}}},
            {"arrival_tolerance", 5.0},
            {"arrival_speed", 1.0}}},
          {"run", {{"guidance_period_s", 0.5}, {"realtime", false}}}};
}

struct Events {
  std::vector<std::string> items;
  static void add(void* ctx, const char* json) { static_cast<Events*>(ctx)->items.push_back(json); }
};

TEST(IntoptoaPlugin, FliesWithoutObstaclesAndReportsSolverSummary) {
  const ofn_guidance_api* api = intoptoa_guidance_api();
  ASSERT_EQ(api->abi_version, OFN_GUIDANCE_ABI_VERSION);
  Events ev;
  ofn_guidance_host host{&ev, &Events::add, "", nullptr};
  const std::string cfg =
      context({{"intoptoa", {{"latency_steps", 1}, {"horizon", {{"clearance", "3 m"}}}}},
               {"perception", nlohmann::json::object()}})
          .dump();
  char err[512] = {0};
  void* self = api->create(cfg.c_str(), &host, err, sizeof err);
  ASSERT_NE(self, nullptr) << err;
  ofn_guidance_inputs in{};
  in.nav.q_WB[0] = 1.0;
  in.nav.p_W[2] = 10.0;
  in.nav.v_W[0] = 3.0;
  ofn_command_sample c{};
  for (int k = 0; k < 6; ++k) {
    in.t_s = in.nav.t_s = 0.5 * k;
    ASSERT_EQ(api->step(self, &in), OFN_GUIDANCE_OK) << api->last_error(self);
    const int rc = api->sample(self, in.t_s + 0.5, &c);
    if (k >= 1) {
      ASSERT_EQ(rc, 0);
      ASSERT_EQ(c.valid, 1);
    }
    if (c.valid) {
      for (int i = 0; i < 3; ++i) {
        in.nav.p_W[i] = c.p_W[i];
        in.nav.v_W[i] = c.v_W[i];
        in.nav.a_W[i] = c.a_W[i];
      }
    }
  }
  EXPECT_GT(in.nav.p_W[0], 5.0);
  EXPECT_NEAR(in.nav.p_W[1], 0.0, 0.1);
  const auto summary = nlohmann::json::parse(api->summary_json(self));
  EXPECT_EQ(summary.at("solver").at("solves").get<int>(), 6);
  EXPECT_EQ(summary.at("solver").at("failures").get<int>(), 0);
  EXPECT_GT(summary.at("solver").at("median_ms").get<double>(), 0.0);
  const std::size_t n = api->log_column_count(self);
  ASSERT_GE(n, 6u);
  EXPECT_STREQ(api->log_column_name(self, 0), "intoptoa_climb_limit_mps");
  std::vector<double> vals(n);
  api->log_values(self, vals.data());
  EXPECT_DOUBLE_EQ(vals[2], 1.0);  // last solve ok
  api->destroy(self);
}

// The plug-in claims each file it places under the host's output folder before it is there
// (ofn_guidance_host::claim_output), so that a run killed after the file is in place leaves it
// listed; a refused claim is an error naming the file, and nothing is written under that name.
struct Claims {
  std::filesystem::path dir;
  std::vector<std::string> names;
  std::vector<std::string> existed;  // names whose file was already there when claimed
  std::string refuse;                // a name to refuse
  static int claim(void* ctx, const char* rel) {
    auto* c = static_cast<Claims*>(ctx);
    c->names.push_back(rel);
    if (std::filesystem::exists(c->dir / rel)) c->existed.push_back(rel);
    return c->refuse == rel ? 1 : 0;
  }
  static void event(void*, const char*) {}
};

void fly_six_steps(const ofn_guidance_api* api, void* self, bool expect_ok) {
  ofn_guidance_inputs in{};
  in.nav.q_WB[0] = 1.0;
  in.nav.p_W[2] = 10.0;
  for (int k = 0; k < 6; ++k) {
    in.t_s = in.nav.t_s = 0.5 * k;
    const int r = api->step(self, &in);
    if (!expect_ok) {
      ASSERT_EQ(r, OFN_GUIDANCE_ERROR);
      return;
    }
    ASSERT_EQ(r, OFN_GUIDANCE_OK) << api->last_error(self);
  }
}

TEST(IntoptoaPlugin, ClaimsEachOutputFileBeforePlacingIt) {
  const std::string cfg =
      context({{"intoptoa", {{"latency_steps", 1}}}, {"perception", nlohmann::json::object()}})
          .dump();
  const ofn_guidance_api* api = intoptoa_guidance_api();
  Claims claims;
  claims.dir = ofn::test::fresh_tmp_dir("plugin_claims");
  std::filesystem::remove_all(claims.dir);
  const std::string dir = claims.dir.string();
  ofn_guidance_host host{&claims, &Claims::event, dir.c_str(), &Claims::claim};
  char err[512] = {0};
  void* self = api->create(cfg.c_str(), &host, err, sizeof err);
  ASSERT_NE(self, nullptr) << err;
  fly_six_steps(api, self, true);
  (void)api->summary_json(self);  // the host asks for it at the end: the logs are placed
  api->destroy(self);
  EXPECT_TRUE(claims.existed.empty()) << claims.existed.front() << " was there before its claim";
  std::size_t placed = 0;
  for (const auto& e : std::filesystem::directory_iterator(claims.dir)) {
    const std::string name = e.path().filename().string();
    if (name.front() == '.') continue;
    ++placed;
    EXPECT_NE(std::find(claims.names.begin(), claims.names.end(), name), claims.names.end())
        << name << " was placed without a claim";
  }
  EXPECT_GE(placed, 4u);  // grid.csv, cuboids.csv, global_path.csv, cuboids.json, solves.csv

  // A refused name: the step fails with a message naming the file, which is not written.
  Claims refusing;
  refusing.dir = ofn::test::fresh_tmp_dir("plugin_claims_refused");
  std::filesystem::remove_all(refusing.dir);
  refusing.refuse = "cuboids.json";
  const std::string dir2 = refusing.dir.string();
  ofn_guidance_host host2{&refusing, &Claims::event, dir2.c_str(), &Claims::claim};
  void* self2 = api->create(cfg.c_str(), &host2, err, sizeof err);
  ASSERT_NE(self2, nullptr) << err;
  fly_six_steps(api, self2, false);
  EXPECT_NE(std::string(api->last_error(self2)).find("cuboids.json"), std::string::npos)
      << api->last_error(self2);
  api->destroy(self2);
  EXPECT_FALSE(std::filesystem::exists(refusing.dir / "cuboids.json"));
}

TEST(IntoptoaPlugin, RefusesBadConfiguration) {
  const ofn_guidance_api* api = intoptoa_guidance_api();
  const std::string cfg =
      context({{"intoptoa", {{"horizon", {{"clearence", 3.0}}}}}}).dump();  // misspelt key
  char err[512] = {0};
  EXPECT_EQ(api->create(cfg.c_str(), nullptr, err, sizeof err), nullptr);
  EXPECT_NE(std::string(err).find("clearence"), std::string::npos) << err;
}

TEST(IntoptoaPlugin, BuiltinParserValidatesWithLocations) {
  const guidance::BuiltinGuidance b = intoptoa_guidance_builtin();
  EXPECT_EQ(b.name, "intoptoa");
  const core::ConfigNode root =
      core::parse_yaml("intoptoa:\n  horizon:\n    clearance: 19.8 ft\nperception: {}\n", "g.yaml");
  core::Section s(&root, "guidance");
  const nlohmann::json j = b.parse(s);
  EXPECT_EQ(j.at("intoptoa").at("horizon").at("clearance").get<std::string>(), "19.8 ft");
  const core::ConfigNode bad = core::parse_yaml("intoptoa:\n  latency_steps: -1\n", "g.yaml");
  core::Section sb(&bad, "guidance");
  EXPECT_THROW(b.parse(sb), core::ConfigError);
}

}  // namespace
}  // namespace ofn::intoptoa

namespace ofn::intoptoa {
namespace {

TEST(IntoptoaPlugin, ClimbsOverAWallSeenByLidar) {
  // End to end through the plug-in: synthetic LIDAR hits on a 15 m high, thin wall across the
  // leg at x = 40 m feed the perception grid; the planner (perfect tracking) must pass above it
  // with the 3 m clearance, less 1 m for the grid's smoothing. The grid's 7 x 7 cell average
  // (Eq. 88, 5.3 m) lowers a thin wall; with the default 1.5 m safety margin the command passed
  // at 14.1 m, below the wall's top: the margin (4 m here) must exceed the averaging half-width.
  const ofn_guidance_api* api = intoptoa_guidance_api();
  const std::string cfg =
      context(
          {{"intoptoa", {{"latency_steps", 1}, {"horizon", {{"clearance", 3.0}, {"w_max", 3.0}}}}},
           {"perception", {{"grid", {{"safety_margin", 4.0}}}}}})
          .dump();
  char err[512] = {0};
  void* self = api->create(cfg.c_str(), nullptr, err, sizeof err);
  ASSERT_NE(self, nullptr) << err;
  ofn_guidance_inputs in{};
  in.nav.q_WB[0] = 1.0;
  in.nav.p_W[2] = 10.0;
  in.nav.v_W[0] = 3.0;
  std::vector<ofn_lidar_point> pts;
  double z_over_wall = 1e9;
  int fallbacks = 0;
  for (int k = 0; k < 40; ++k) {
    const double t = 0.5 * k;
    in.t_s = in.nav.t_s = t;
    pts.clear();
    for (int iy = -40; iy <= 40; ++iy) {
      for (int iz = 0; iz <= 30; ++iz) {
        ofn_lidar_point p{};
        p.t_s = t;
        for (int i = 0; i < 3; ++i) p.origin_W[i] = in.nav.p_W[i];
        p.point_W[0] = 40.0;
        p.point_W[1] = 0.5 * iy;
        p.point_W[2] = 0.5 * iz;
        p.range = std::sqrt(std::pow(p.point_W[0] - p.origin_W[0], 2) +
                            std::pow(p.point_W[1] - p.origin_W[1], 2) +
                            std::pow(p.point_W[2] - p.origin_W[2], 2));
        p.hit = p.point_W[0] > in.nav.p_W[0] ? 1 : 0;
        p.object_class = -1;
        if (p.hit) pts.push_back(p);
      }
    }
    in.points = pts.data();
    in.n_points = pts.size();
    ASSERT_NE(api->step(self, &in), OFN_GUIDANCE_ERROR) << api->last_error(self);
    ofn_command_sample c{};
    api->sample(self, t + 0.5, &c);
    if (!c.valid) continue;
    for (int i = 0; i < 3; ++i) {
      in.nav.p_W[i] = c.p_W[i];
      in.nav.v_W[i] = c.v_W[i];
      in.nav.a_W[i] = c.a_W[i];
    }
    // The command over this step, finely: where it is within 2 m of the wall face.
    for (int i = 0; i <= 20; ++i) {
      ofn_command_sample f{};
      api->sample(self, t + 0.025 * i, &f);
      if (f.valid && std::abs(f.p_W[0] - 40.0) < 2.0) z_over_wall = std::min(z_over_wall, f.p_W[2]);
    }
    std::vector<double> vals(api->log_column_count(self));
    api->log_values(self, vals.data());
    fallbacks += vals[3] > 0.5;
    if (getenv("OFN_DEBUG"))
      std::printf("k %d x %.1f z %.1f it %g ok %g tf %g\n", k, in.nav.p_W[0], in.nav.p_W[2],
                  vals[1], vals[2], vals[4]);
  }
  EXPECT_GT(in.nav.p_W[0], 45.0) << "did not pass the wall";
  ASSERT_LT(z_over_wall, 1e9) << "never sampled over the wall";
  EXPECT_GT(z_over_wall, 15.0 + 3.0 - 1.0);
  std::printf("lowest command height within 2 m of the wall: %.2f m\n", z_over_wall);
  EXPECT_EQ(fallbacks, 0);
  const auto summary = nlohmann::json::parse(api->summary_json(self));
  std::printf("%s\n", summary.dump().c_str());
  api->destroy(self);
}

}  // namespace
}  // namespace ofn::intoptoa

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "guidance/intoptoa/plugin.h"
#include "sim/core/config.h"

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
  ofn_guidance_host host{&ev, &Events::add, ""};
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

// End to end: scenes/studies/study_fig12_time_optimal.yaml through run_study_file (about 25 s:
// label slow), its t_f against the closed form, the lag reference and the Fig. 11 choice.
#include <gtest/gtest.h>
#include "tests/test_tmp.h"

#include <filesystem>

#include "guidance/studies/runner.h"
#include "guidance/studies/studies.h"

namespace ofn::studies {
namespace {

TEST(Studies, Fig12EndToEnd) {
  const auto out = ofn::test::process_tmp() / "studies_fig12";
  std::filesystem::remove_all(out);
  const auto j = run_study_file(
      std::filesystem::path(OFN_SOURCE_DIR) / "scenes/studies/study_fig12_time_optimal.yaml", out);
  const auto& c0 = j["cases"][0];
  ASSERT_EQ(c0["name"], "fig12");
  // z0 = 10 ft (dz 210 ft): the phases give the closed form 210 / 30 + 30 / 16.087 = 8.8649 s
  // (the thesis: 8.894 s); the thesis basis, reported beside, 9.5656 s (measured).
  const double tc = c0["closed_form"]["t_f_s"].get<double>();
  EXPECT_NEAR(tc, 8.86486, 1e-4);
  EXPECT_NEAR(c0["t_f_s"].get<double>(), tc, 1e-6 * tc);
  EXPECT_EQ(c0["directions"]["vertical"]["transcription"], "phases");
  EXPECT_EQ(c0["directions"]["vertical"]["other"]["transcription"], "thesis_basis");
  // PIN: 9.5656 s is ofnsim's own thesis-basis result (measured, not derived); its independent
  // check is the closed form above, which it must exceed (the basis cannot jump in a).
  EXPECT_NEAR(c0["directions"]["vertical"]["other"]["t_f_s"].get<double>(), 9.5656, 0.01);
  EXPECT_GT(c0["directions"]["vertical"]["other"]["t_f_s"].get<double>(), tc);
  // Convergence rows: the thesis basis at 5 intervals is 8.2 % high; the phases at 1 interval
  // per phase match.
  bool saw_thesis = false, saw_phases = false;
  for (const auto& r : c0["closed_form"]["nlp"]) {
    if (r["transcription"] == "thesis_basis" && r["intervals"] == 5) {
      saw_thesis = true;
      // PIN: +8.2 % measured with ofnsim (docs/studies.md); independently it must be above 0.
      EXPECT_NEAR(r["error"].get<double>(), 0.082, 0.005);
      EXPECT_GT(r["error"].get<double>(), 0.0);
    }
    if (r["transcription"] == "phases" && r["intervals"] == 1) {
      saw_phases = true;
      EXPECT_LT(std::abs(r["error"].get<double>()), 1e-6);
    }
  }
  EXPECT_TRUE(saw_thesis && saw_phases);
  // The lag case: within 0.1 % of the shooting reference, which the collocation confirms.
  const auto& lag = j["cases"][3];
  ASSERT_EQ(lag["name"], "fig12_lag");
  const double tl = lag["lag_reference"]["t_f_s"].get<double>();
  EXPECT_LT(std::abs(lag["t_f_s"].get<double>() / tl - 1.0), 1e-3);
  for (const auto& r : lag["lag_reference"]["collocation"])
    EXPECT_LT(std::abs(r["difference"].get<double>()), 1e-4);
  // Fig. 11 / Eq. 74: the 150 ft wide obstacle (Fig. 20 case 2) is avoided sideways.
  EXPECT_EQ(j["cases"][6]["name"], "fig11_case2");
  EXPECT_EQ(j["cases"][6]["chosen"], "horizontal");
  EXPECT_TRUE(std::filesystem::exists(out / "fig12_vertical.csv"));
  std::filesystem::remove_all(out);
}

}  // namespace
}  // namespace ofn::studies

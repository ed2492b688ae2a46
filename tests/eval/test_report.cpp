// Text table, JSON and error CSV; and a whole evaluation through files, as `canyon eval` runs it.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "common/data_paths.h"
#include "common/geodesy.h"
#include "eval/report.h"
#include "solution/readers.h"
#include "solution/writers.h"

using namespace canyon;

namespace {

const Eigen::Vector3d kOrigin = geodeticToEcef({35.0 * kDeg, 139.0 * kDeg, 50.0});

SolutionEpoch epoch(int i, const Eigen::Vector3d& enu, Quality q) {
  SolutionEpoch e;
  e.time = GpsTime::fromWeekTow(2300, 1000.0 + i);
  e.pos = enuToEcef(enu + Eigen::Vector3d(0.5 * i, 0, 0), kOrigin);
  e.quality = q;
  e.num_sats = 10;
  return e;
}

EvalMetrics sample() {
  MatchResult m;
  m.solution_epochs = 3;
  m.expected_epochs = 4;
  m.errors = {{GpsTime::fromWeekTow(2300, 1), Quality::Float, {3, 4, 0}, false},
              {GpsTime::fromWeekTow(2300, 2), Quality::Float, {3, 4, 0}, true}};
  return computeMetrics(m);
}

}  // namespace

TEST(Report, TableShowsBothGroupsAndDashesForEmpty) {
  std::ostringstream out;
  printReport(out, sample(), {"sol.pos", "truth.csv"});
  const std::string s = out.str();
  EXPECT_NE(s.find("solution: sol.pos"), std::string::npos);
  EXPECT_NE(s.find("availability (%)         50.00      0.00"), std::string::npos) << s;
  EXPECT_NE(s.find("RMS horizontal (m)      5.0000         -"), std::string::npos) << s;
  EXPECT_NE(s.find("wrong-fix rate (%)"), std::string::npos);
  EXPECT_NE(s.find("95% 3D (m)"), std::string::npos);
}

TEST(Report, JsonHasEveryFigureNullForNaNAndEscapedNames) {
  const std::string j = reportJson(sample(), {"dir\\my \"sol\".pos", "truth.csv"});
  EXPECT_NE(j.find("\"solution\": \"dir\\\\my \\\"sol\\\".pos\""), std::string::npos) << j;
  EXPECT_NE(j.find("\"availability\": 0.5"), std::string::npos) << j;
  EXPECT_NE(j.find("\"rms_h_m\": 5"), std::string::npos) << j;
  EXPECT_NE(j.find("\"wrong_fix_rate\": null"), std::string::npos) << j;
  for (const char* key : {"rms_e_m", "rms_n_m", "rms_u_m", "rms_3d_m", "mean_e_m", "p50_h_m", "p68_h_m", "p95_h_m",
                          "p50_3d_m", "p68_3d_m", "p95_3d_m", "max_3d_m", "fix_rate", "epochs", "\"fixed\": {"})
    EXPECT_NE(j.find(key), std::string::npos) << key;
  EXPECT_EQ(j.find("nan"), std::string::npos);
}

TEST(Report, ErrorCsv) {
  MatchResult m;
  m.errors = {{GpsTime::fromWeekTow(2300, 1.5), Quality::Fixed, {0.3, 0.4, -1.2}, true}};
  std::ostringstream out;
  writeErrorCsv(out, m);
  EXPECT_EQ(out.str(),
            "gps_week,gps_tow_s,gps_time_ns,e_m,n_m,u_m,h_m,err_3d_m,quality,interpolated\n"
            "2300,1.500000,1391040001500000000,0.3000,0.4000,-1.2000,0.5000,1.3000,1,1\n");
}

TEST(Report, EndToEndThroughFilesWithKnownOffset) {
  const auto dir = std::filesystem::temp_directory_path() / "canyon_eval_e2e";
  std::filesystem::create_directories(dir);
  const std::string sol_path = (dir / "sol.pos").string(), truth_path = (dir / "truth.csv").string();
  {
    std::ofstream truth(truth_path);
    truth << kTruthCsvHeader << '\n';
    for (int i = 0; i < 60; ++i) truth << truthCsvRow(epoch(i, Eigen::Vector3d::Zero(), Quality::Single)) << '\n';
    auto w = makeSolutionWriter(sol_path, SolutionInfo{});
    for (int i = 0; i < 60; ++i) {
      if (i == 30) continue;                                               // an outage
      const bool wrong = i == 40;                                          // one wrong fix
      w->write(epoch(i, wrong ? Eigen::Vector3d(0.3, 0, 0) : Eigen::Vector3d(0.03, 0.04, 0),
                     i < 20 ? Quality::Float : Quality::Fixed));
    }
    w->finish();
  }
  Diagnostics diag(true);
  const auto sol = readTrajectory(sol_path, diag);
  const auto truth = readTrajectory(truth_path, diag);
  const EvalMetrics r = computeMetrics(matchToTruth(sol, truth));
  EXPECT_EQ(r.all.epochs, 59u);
  EXPECT_EQ(r.match.expected_epochs, 60u);
  EXPECT_NEAR(r.all.availability, 59.0 / 60.0, 1e-12);
  EXPECT_EQ(r.fixed_epochs, 39u);
  EXPECT_EQ(r.wrong_fixes, 1u);
  EXPECT_NEAR(r.fixed.wrong_fix_rate, 1.0 / 39.0, 1e-12);
  EXPECT_NEAR(r.all.fix_rate, 39.0 / 59.0, 1e-12);
  EXPECT_NEAR(r.all.error.p50_h, 0.05, 2e-4);  // to the .pos file's printed precision
  EXPECT_NEAR(r.fixed.error.max_3d, 0.3, 2e-4);
  std::filesystem::remove_all(dir);
}

TEST(Report, RealRtklibSolutionAgainstSurveyedPoint) {
  const auto root = dataRoot(CANYON_SOURCE_DIR);
  const auto path = root ? *root / "gnss/matrtklib_static_septentrio_2024/rover_rtk.pos" : std::filesystem::path();
  if (!root || !std::filesystem::exists(path)) GTEST_SKIP() << "skipped: data not found";
  Diagnostics diag(true);
  const auto sol = readTrajectory(path.string(), diag);
  // rover_position.txt of the same data set.
  const EvalMetrics r = computeMetrics(matchToPoint(sol, parseTruthPoint("35.13469901,136.97757549,104.8626")));
  EXPECT_EQ(r.all.epochs, 301u);
  EXPECT_DOUBLE_EQ(r.all.availability, 1.0);
  EXPECT_DOUBLE_EQ(r.all.fix_rate, 1.0);
  EXPECT_DOUBLE_EQ(r.fixed.wrong_fix_rate, 0.0);
  EXPECT_LT(r.fixed.error.rms_3d, 0.01);
}

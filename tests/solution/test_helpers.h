#pragma once
// Helpers shared by the solution module's tests: synthetic epochs and scratch files.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "common/geodesy.h"
#include "solution/solution.h"

namespace canyon::test {

/// A scratch directory per test, removed at the end.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            (std::string("canyon_") + info->test_suite_name() + "_" + info->name());
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

inline std::string readFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// An epoch near Nagoya with a full ENU covariance, given in ECEF as the estimator gives it.
inline SolutionEpoch sampleEpoch(int i) {
  SolutionEpoch e;
  e.time = GpsTime::fromCalendar({2024, 6, 24, 8, 20, 0.0}) + static_cast<double>(i);
  const Geodetic g{(35.134699011 + 1e-6 * i) * kDeg, (136.977575483 - 2e-6 * i) * kDeg, 104.8619 + 0.01 * i};
  e.pos = geodeticToEcef(g);
  Eigen::Matrix3d c_enu;
  c_enu << 0.0024 * 0.0024, 0.0008 * 0.0008, -0.0013 * 0.0013,  //
      0.0008 * 0.0008, 0.0025 * 0.0025, -0.0024 * 0.0024,        //
      -0.0013 * 0.0013, -0.0024 * 0.0024, 0.0069 * 0.0069;
  e.pos_cov = covEnuToEcef(c_enu, g.lat, g.lon);
  e.quality = i % 3 == 0 ? Quality::Float : Quality::Fixed;
  e.num_sats = 20 + i % 5;
  e.age_s = 1.0;
  e.ratio = 3.5 + i;
  e.num_fixed = 15;
  e.gdop = 1.7;
  e.vel = rotEcefToEnu(g.lat, g.lon).transpose() * Eigen::Vector3d(1.5, -0.5, 0.02);
  e.has_velocity = true;
  e.q_enu_body = Eigen::Quaterniond(Eigen::AngleAxisd(0.3 + 0.01 * i, Eigen::Vector3d::UnitZ())).normalized();
  e.has_attitude = i % 2 == 0;
  e.clock_drift_mps = 0.25;
  return e;
}

inline std::string dataFile(const std::string& rel) {
  return std::string(CANYON_SOURCE_DIR) + "/tests/data/" + rel;
}

}  // namespace canyon::test

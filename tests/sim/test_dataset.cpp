#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/diagnostics.h"
#include "config/calibration_yaml.h"
#include "sim/dataset_writer.h"
#include "sim/scenario_yaml.h"
#include "sim/simulate.h"
#include "sim/world.h"
#include "solution/readers.h"
#include "temp_dir.h"

using namespace canyon;
using namespace canyon::sim;
namespace fs = std::filesystem;

namespace {

using test::TempDir;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::map<std::string, std::string> allFiles(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out[fs::relative(e.path(), dir).string()] = slurp(e.path());
  return out;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

Scenario shortScenario() {
  Scenario s = scenarioByName("dense-traffic");
  s.duration_s = 1.0;
  return s;
}

}  // namespace

TEST(Dataset, SameScenarioAndSeedGiveIdenticalBytes) {
  const TempDir a("det_a"), b("det_b"), c("det_c");
  simulate(shortScenario(), 7, a.string(), nullptr);
  simulate(shortScenario(), 7, b.string(), nullptr);
  simulate(shortScenario(), 8, c.string(), nullptr);
  const auto fa = allFiles(a), fb = allFiles(b), fc = allFiles(c);
  ASSERT_EQ(fa.size(), fb.size());
  for (const auto& [name, bytes] : fa) {
    ASSERT_TRUE(fb.count(name)) << name;
    EXPECT_TRUE(bytes == fb.at(name)) << name;
  }
  EXPECT_NE(fa.at("imu0/data.csv"), fc.at("imu0/data.csv")) << "another seed, other noise";
  EXPECT_EQ(fa.at("truth.csv"), fc.at("truth.csv")) << "the world does not depend on the seed";
}

TEST(Dataset, ImagesDoNotDependOnTheThreadCount) {
  const World w = buildWorld(shortScenario(), 3);
  const TempDir a("thr_a"), b("thr_b");
  writeCameras(w, a.string(), nullptr, 1);
  writeCameras(w, b.string(), nullptr, 3);
  const auto fa = allFiles(a), fb = allFiles(b);
  ASSERT_EQ(fa.size(), fb.size());
  for (const auto& [name, bytes] : fa) EXPECT_TRUE(bytes == fb.at(name)) << name;
}

TEST(Dataset, FilesFollowTheLayout) {
  const TempDir dir("layout");
  Scenario s = shortScenario();
  s.duration_s = 2.0;
  SimulationSummary sum;
  simulate(s, 1, dir.string(), nullptr, &sum);
  // IMU and truth: header, count, period.
  const auto imu = lines(slurp(dir / "imu0" / "data.csv"));
  ASSERT_EQ(imu.size(), 401u);
  EXPECT_EQ(imu[0], "#timestamp [ns],w_x,w_y,w_z [rad/s],a_x,a_y,a_z [m/s^2]");
  const auto truth = lines(slurp(dir / "truth.csv"));
  ASSERT_EQ(truth.size(), 201u);
  EXPECT_EQ(truth[0], std::string(kTruthCsvHeader));
  Diagnostics diag;
  const auto epochs = readTrajectory((dir / "truth.csv").string(), diag);
  ASSERT_EQ(epochs.size(), 200u);
  EXPECT_EQ(epochs[1].time.ns - epochs[0].time.ns, 10'000'000);
  EXPECT_EQ(epochs[0].time, s.startTime());
  EXPECT_EQ(diag.count(), 0u);
  // Camera lists name existing images.
  for (const char* cam : {"cam0", "cam1"}) {
    const auto list = lines(slurp(dir / cam / "data.csv"));
    ASSERT_EQ(list.size(), 21u);
    EXPECT_EQ(list[0], "#timestamp [ns],filename");
    const std::string name = list[5].substr(list[5].find(',') + 1);
    EXPECT_TRUE(fs::exists(dir / cam / "data" / name)) << name;
    const cv::Mat im = cv::imread((dir / cam / "data" / name).string(), cv::IMREAD_UNCHANGED);
    EXPECT_EQ(im.cols, 752);
    EXPECT_EQ(im.rows, 480);
    EXPECT_EQ(im.type(), CV_8UC1);
  }
  // calib.yaml and scenario.yaml read back.
  const Calibration calib = config::readCalibration((dir / "calib.yaml").string());
  ASSERT_EQ(calib.cameras.size(), 2u);
  EXPECT_DOUBLE_EQ(calib.imu.gyro_noise_density, s.imu.gyro_noise_density);
  EXPECT_TRUE(calib.lever_arm_b.isApprox(s.gnss.antenna_lever_arm_b));
  const Scenario used = loadScenario((dir / "scenario.yaml").string());
  EXPECT_FALSE(used.trajectory.waypoints.empty()) << "the automatic route is written out";
  EXPECT_EQ(formatScenario(used), slurp(dir / "scenario.yaml"));
  // Re-simulating from the written scenario gives the same truth.
  const TempDir again("layout_again");
  simulate(used, 1, again.string(), nullptr);
  EXPECT_EQ(slurp(again / "truth.csv"), slurp(dir / "truth.csv"));
  EXPECT_EQ(slurp(again / "cam0" / "data.csv"), slurp(dir / "cam0" / "data.csv"));

  // objects.csv agrees with the label images.
  const auto rows = lines(slurp(dir / "labels" / "objects.csv"));
  ASSERT_GT(rows.size(), 1u);
  EXPECT_EQ(rows[0], "#timestamp [ns],camera,object_id,class,coco_id,moving,x_min,y_min,x_max,y_max,pixels");
  std::size_t checked = 0;
  for (std::size_t k = 1; k < rows.size(); ++k) {
    std::vector<std::string> f;
    std::stringstream ss(rows[k]);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    ASSERT_EQ(f.size(), 11u);
    const cv::Mat lab = cv::imread((dir / "labels" / ("cam" + f[1]) / (f[0] + ".png")).string(), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(lab.type(), CV_16UC1);
    const auto id = static_cast<uint16_t>(std::stoi(f[2]));
    const cv::Mat mask = lab == id;
    EXPECT_EQ(static_cast<std::size_t>(cv::countNonZero(mask)), std::stoul(f[10]));
    const cv::Rect box = cv::boundingRect(mask);
    EXPECT_EQ(box.x, std::stoi(f[6]));
    EXPECT_EQ(box.y, std::stoi(f[7]));
    EXPECT_EQ(box.x + box.width - 1, std::stoi(f[8]));
    EXPECT_EQ(box.y + box.height - 1, std::stoi(f[9]));
    EXPECT_TRUE(f[3] == "car" || f[3] == "bus" || f[3] == "truck" || f[3] == "person" || f[3] == "bicycle") << f[3];
    ++checked;
  }
  EXPECT_GT(checked, 20u);
  EXPECT_GT(sum.objects, 100u);
  EXPECT_GT(sum.cameras.moving_share_max, 0.0);
}

TEST(Dataset, TunnelBlocksTheSkyForItsDuration) {
  const World w = buildWorld(scenarioByName("tunnel"), 1);
  const auto& tun = w.scenario.trajectory.tunnel;
  auto zenithBlocked = [&](double t) {
    const BodyState b = w.trajectory.at(t);
    return w.city.blocked(b.p_w_b + b.R_w_b * w.scenario.gnss.antenna_lever_arm_b, Eigen::Vector3d::UnitZ());
  };
  for (double t = tun.start_s + 0.2; t < tun.start_s + tun.duration_s - 0.2; t += 0.5) EXPECT_TRUE(zenithBlocked(t)) << t;
  EXPECT_FALSE(zenithBlocked(tun.start_s - 3.0));
  EXPECT_FALSE(zenithBlocked(tun.start_s + tun.duration_s + 3.0));
}

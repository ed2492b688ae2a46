#include "config/calibration_yaml.h"

#include <fmt/format.h>
#include <fstream>
#include <sstream>
#include <yaml-cpp/yaml.h>

#include "common/diagnostics.h"

namespace canyon::config {
namespace {

template <typename T>
T need(const YAML::Node& n, const std::string& key, const std::string& file) {
  if (!n[key]) throw InputError(file, 0, fmt::format("calibration: missing key '{}'", key));
  try {
    return n[key].as<T>();
  } catch (const YAML::Exception&) {
    throw InputError(file, static_cast<std::size_t>(n[key].Mark().line + 1),
                     fmt::format("calibration: key '{}' has the wrong type", key));
  }
}

template <typename T>
T opt(const YAML::Node& n, const std::string& key, T fallback, const std::string& file) {
  return n[key] ? need<T>(n, key, file) : fallback;
}

std::vector<double> numbers(const YAML::Node& n, const std::string& key, std::size_t min, std::size_t max,
                            const std::string& file) {
  auto v = need<std::vector<double>>(n, key, file);
  if (v.size() < min || v.size() > max)
    throw InputError(file, static_cast<std::size_t>(n[key].Mark().line + 1),
                     fmt::format("calibration: '{}' needs {} to {} numbers, has {}", key, min, max, v.size()));
  return v;
}

std::string list(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += fmt::format("{}{:.17g}", i ? ", " : "", v[i]);
  return s + "]";
}

}  // namespace

Calibration parseCalibration(const std::string& text, const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(file, static_cast<std::size_t>(e.mark.line + 1), "YAML: " + e.msg);
  }
  if (!root.IsMap()) throw InputError(file, 1, "calibration must be a YAML map");
  Calibration c;
  if (root["cameras"]) {
    for (const auto& n : root["cameras"]) {
      CameraCalibration cam;
      cam.name = opt<std::string>(n, "name", cam.name, file);
      cam.width = need<int>(n, "width", file);
      cam.height = need<int>(n, "height", file);
      cam.model = opt<std::string>(n, "model", cam.model, file);
      cam.distortion = opt<std::string>(n, "distortion", cam.distortion, file);
      if (cam.model != "pinhole") throw InputError(file, 0, "calibration: unsupported camera model " + cam.model);
      if (cam.distortion != "radtan" && cam.distortion != "equidistant" && cam.distortion != "none")
        throw InputError(file, 0, "calibration: unsupported distortion " + cam.distortion);
      const auto k = numbers(n, "intrinsics", 4, 4, file);
      cam.fx = k[0], cam.fy = k[1], cam.cx = k[2], cam.cy = k[3];
      if (n["distortion_coeffs"]) cam.dist = numbers(n, "distortion_coeffs", 0, 8, file);
      if (n["T_b_c"]) {
        const auto t = numbers(n, "T_b_c", 16, 16, file);
        Eigen::Matrix4d m;
        for (int i = 0; i < 16; ++i) m(i / 4, i % 4) = t[static_cast<std::size_t>(i)];
        cam.T_b_c.matrix() = m;
      }
      cam.rate_hz = opt<double>(n, "rate_hz", cam.rate_hz, file);
      cam.time_offset_s = opt<double>(n, "time_offset_s", cam.time_offset_s, file);
      if (cam.width <= 0 || cam.height <= 0 || cam.fx <= 0 || cam.fy <= 0)
        throw InputError(file, 0, "calibration: camera " + cam.name + " has non-positive size or focal length");
      c.cameras.push_back(cam);
    }
  }
  if (const auto imu = root["imu"]) {
    c.imu.rate_hz = opt<double>(imu, "rate_hz", c.imu.rate_hz, file);
    c.imu.gyro_noise_density = need<double>(imu, "gyro_noise_density", file);
    c.imu.gyro_random_walk = need<double>(imu, "gyro_random_walk", file);
    c.imu.accel_noise_density = need<double>(imu, "accel_noise_density", file);
    c.imu.accel_random_walk = need<double>(imu, "accel_random_walk", file);
  }
  if (const auto g = root["gnss"]) {
    const auto l = numbers(g, "lever_arm_b", 3, 3, file);
    c.lever_arm_b = {l[0], l[1], l[2]};
  }
  return c;
}

Calibration readCalibration(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open calibration file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseCalibration(ss.str(), path);
}

std::string formatCalibration(const Calibration& c) {
  std::string s = "# canyon calibration. Body frame b = IMU frame; T_b_c maps camera points to body.\n";
  s += "cameras:\n";
  for (const auto& cam : c.cameras) {
    std::vector<double> t;
    for (int i = 0; i < 16; ++i) t.push_back(cam.T_b_c.matrix()(i / 4, i % 4));
    s += fmt::format("  - name: {}\n    width: {}\n    height: {}\n    model: {}\n    distortion: {}\n", cam.name,
                     cam.width, cam.height, cam.model, cam.distortion);
    s += fmt::format("    intrinsics: {}  # fx, fy, cx, cy [px]\n", list({cam.fx, cam.fy, cam.cx, cam.cy}));
    s += fmt::format("    distortion_coeffs: {}\n    T_b_c: {}\n", list(cam.dist), list(t));
    s += fmt::format("    rate_hz: {:.17g}\n    time_offset_s: {:.17g}\n", cam.rate_hz, cam.time_offset_s);
  }
  s += fmt::format("imu:\n  rate_hz: {:.17g}\n  gyro_noise_density: {:.17g}  # rad/s/sqrt(Hz)\n", c.imu.rate_hz,
                   c.imu.gyro_noise_density);
  s += fmt::format("  gyro_random_walk: {:.17g}  # rad/s^2/sqrt(Hz)\n", c.imu.gyro_random_walk);
  s += fmt::format("  accel_noise_density: {:.17g}  # m/s^2/sqrt(Hz)\n", c.imu.accel_noise_density);
  s += fmt::format("  accel_random_walk: {:.17g}  # m/s^3/sqrt(Hz)\n", c.imu.accel_random_walk);
  s += fmt::format("gnss:\n  lever_arm_b: {}  # antenna in body frame [m]\n",
                   list({c.lever_arm_b.x(), c.lever_arm_b.y(), c.lever_arm_b.z()}));
  return s;
}

void writeCalibration(const std::string& path, const Calibration& c) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << formatCalibration(c);
}

}  // namespace canyon::config

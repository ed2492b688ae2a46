#include "vision/kitti_calib.h"

#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "common/diagnostics.h"

namespace canyon::vision {
namespace {

using Row34 = std::array<double, 12>;

CameraCalibration cameraFromP(const Row34& P, const std::string& name, int width, int height) {
  CameraCalibration c;
  c.name = name;
  c.width = width;
  c.height = height;
  c.model = "pinhole";
  c.distortion = "none";
  c.fx = P[0];
  c.fy = P[5];
  c.cx = P[2];
  c.cy = P[6];
  return c;
}

}  // namespace

KittiStereoCalibration parseKittiCalibration(const std::string& text, const std::string& name,
                                             int width, int height) {
  std::map<std::string, Row34> rows;
  std::map<std::string, std::size_t> row_line;
  std::istringstream in(text);
  std::string line;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const auto colon = line.find(':');
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (colon == std::string::npos) throw InputError(name, line_no, "expected 'KEY: values'");
    const std::string key = line.substr(0, colon);
    if (key != "P0" && key != "P1") continue;  // P2, P3, Tr: not needed for the grey pair
    std::istringstream vals(line.substr(colon + 1));
    Row34 r{};
    for (double& v : r) {
      if (!(vals >> v) || !std::isfinite(v)) {
        throw InputError(name, line_no, key + ": expected 12 numbers (3x4 projection matrix)");
      }
    }
    std::string extra;
    if (vals >> extra) throw InputError(name, line_no, key + ": more than 12 numbers");
    rows[key] = r;
    row_line[key] = line_no;
  }
  for (const char* k : {"P0", "P1"}) {
    if (!rows.count(k)) throw InputError(name, 0, std::string("missing ") + k);
  }
  const Row34& P0 = rows["P0"];
  const Row34& P1 = rows["P1"];
  if (!(P0[0] > 0.0) || !(P0[5] > 0.0)) throw InputError(name, row_line["P0"], "P0: focal length must be positive");
  if (!(P1[0] > 0.0)) throw InputError(name, row_line["P1"], "P1: focal length must be positive");
  KittiStereoCalibration k;
  k.left = cameraFromP(P0, "cam0", width, height);
  k.right = cameraFromP(P1, "cam1", width, height);
  // Relative to cam0: P0 itself may carry a translation (for the colour cameras it does).
  k.baseline_m = -(P1[3] / P1[0] - P0[3] / P0[0]);
  if (!(k.baseline_m > 0.0)) {
    throw InputError(name, row_line["P1"], "P1: baseline must be positive (right camera to the right of P0)");
  }
  k.right.T_b_c.translation() = Eigen::Vector3d(k.baseline_m, 0.0, 0.0);
  return k;
}

KittiStereoCalibration readKittiCalibration(const std::string& path, int width, int height) {
  std::ifstream f(path);
  if (!f) throw InputError(path, 0, "cannot open file");
  std::stringstream ss;
  ss << f.rdbuf();
  return parseKittiCalibration(ss.str(), path, width, height);
}

}  // namespace canyon::vision

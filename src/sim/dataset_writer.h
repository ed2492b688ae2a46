#pragma once
// Writes the parts of a dataset folder (docs/simulator.md, "Dataset folder"):
//   DIR/scenario.yaml       the scenario as used (automatic route resolved into waypoints)
//   DIR/calib.yaml          config::writeCalibration: cameras with T_b_c, IMU noise, lever arm
//   DIR/imu0/data.csv       #timestamp [ns],w_x,w_y,w_z [rad/s],a_x,a_y,a_z [m/s^2]
//   DIR/cam0/data.csv       #timestamp [ns],filename ; images in DIR/cam0/data/<timestamp>.png
//   DIR/cam1/...            the right camera, same layout
//   DIR/truth.csv           kTruthCsvHeader rows at 100 Hz (every GNSS epoch of a 1, 2, 5, 10,
//                           20, 50 or 100 Hz receiver has a truth row): body (IMU) origin
//   DIR/labels/cam0/<timestamp>.png   16-bit object id per pixel (0: static scene or sky)
//   DIR/labels/cam1/<timestamp>.png
//   DIR/labels/objects.csv  #timestamp [ns],camera,object_id,class,coco_id,moving,x_min,y_min,
//                           x_max,y_max,pixels : one row per object visible in a label image
//                           (box of its visible pixels, inclusive), by time, camera, id
//   DIR/labels/object_list.csv  object_id,class,coco_id,moving,length_m,width_m,height_m
// DIR/gnss/ is written by the GNSS synthesis (see simulate.cpp).
// Everything depends only on (world, seed): fixed number formatting, no wall-clock times, rows
// in a fixed order, images identical whatever the thread count.
#include <functional>
#include <string>

#include "sim/world.h"

namespace canyon::sim {

/// stage name, fraction done in [0, 1]
using ProgressFn = std::function<void(const std::string& stage, double fraction)>;

inline constexpr double kTruthRate_hz = 100.0;

void writeScenarioFile(const World& world, const std::string& dir);
void writeCalibrationFile(const World& world, const std::string& dir);
void writeImu(const World& world, const std::string& dir);
void writeTruth(const World& world, const std::string& dir);

struct CameraStats {
  std::size_t frames = 0;            ///< stereo pairs written
  double seconds = 0.0;              ///< wall time (not written anywhere in the dataset)
  double moving_share_mean = 0.0;    ///< cam0: share of pixels on moving objects, mean over frames
  double moving_share_p95 = 0.0;     ///< 95th percentile over frames ("busy stretches")
  double moving_share_max = 0.0;
};

/// Renders and writes both cameras and the labels; `threads` 0: one per core (at most 8).
CameraStats writeCameras(const World& world, const std::string& dir, const ProgressFn& progress, int threads = 0);

}  // namespace canyon::sim

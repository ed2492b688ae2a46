#pragma once
// How the columns of an IMU CSV log map onto ImuSample (imu_sample.h).
//
// A column is named by its 0-based index or by its header text; a header name matches a field
// when both are equal after trimming and after dropping a trailing unit in brackets, so
// "IMU::UncompGyro::X" matches "IMU::UncompGyro::X [rad/s]".
// Time: stamp_ns = (week column ? week * 604800 s : 0) + time column * unit + time_offset_ns,
// read exactly from the decimal text (no float rounding of large GPS-second values).
// Axes: body axis i = axis_sign[i] * sensor axis axis_perm[i], for gyro and accel alike; the
// mapping must be a proper rotation (det +1), so a mirrored axis set is rejected.
//
// Presets (imuCsvPreset):
//   "euroc"             #timestamp [ns],w_x,w_y,w_z [rad/s],a_x,a_y,a_z [m/s^2]  (docs/cli.md)
//   "vn310"             VectorNav VN-310 log as exported by INSTINCT: Time::GpsWeek +
//                       Time::GpsTow [ns], IMU::UncompGyro/UncompAccel (raw, the VN's own bias
//                       compensation not applied). The VN-310 measures in x forward, y right,
//                       z down; the preset turns this into x forward, y left, z up (a rotation
//                       by pi about x) so that a level sensor reads f_b = (0, 0, +g).
//   "vn310-compensated" the same with IMU::AngularRate / IMU::Accel (VN-compensated).
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace canyon::imu {

struct CsvColumn {
  int index = -1;    ///< 0-based column index, used when name is empty
  std::string name;  ///< header text (unit in brackets optional)
  static CsvColumn at(int i) { return {i, {}}; }
  static CsvColumn named(std::string n) { return {-1, std::move(n)}; }
};

enum class TimeUnit { kNanoseconds, kMicroseconds, kMilliseconds, kSeconds };
enum class GyroUnit { kRadPerSec, kDegPerSec };
enum class AccelUnit { kMetrePerSec2, kStandardGravity };

inline constexpr double kStandardGravity = 9.80665;  ///< m/s^2, the "g" of accelerometer data sheets

struct ImuCsvFormat {
  std::string name = "custom";               ///< for messages
  char delimiter = ',';                      ///< field separator
  std::string comment_prefix = "#";          ///< lines starting with it are skipped (empty: none)
  bool has_header = false;                   ///< first non-comment line holds column names
  CsvColumn time = CsvColumn::at(0);         ///< time stamp, or time of week with `week`
  TimeUnit time_unit = TimeUnit::kNanoseconds;
  std::optional<CsvColumn> week;             ///< GPS week number column (time is then time of week)
  int64_t time_offset_ns = 0;                ///< added to every stamp, ns
  std::array<CsvColumn, 3> gyro{CsvColumn::at(1), CsvColumn::at(2), CsvColumn::at(3)};
  GyroUnit gyro_unit = GyroUnit::kRadPerSec;
  std::array<CsvColumn, 3> accel{CsvColumn::at(4), CsvColumn::at(5), CsvColumn::at(6)};
  AccelUnit accel_unit = AccelUnit::kMetrePerSec2;
  std::array<int, 3> axis_perm{0, 1, 2};     ///< body axis i takes sensor axis axis_perm[i]
  std::array<int, 3> axis_sign{1, 1, 1};     ///< ... times axis_sign[i] (+1 or -1)
  double nominal_rate_hz = 0.0;              ///< Hz; 0: the median sample interval sets it
  double gap_factor = 1.5;                   ///< an interval > gap_factor / rate is a gap
  double max_bad_fraction = 0.1;             ///< more malformed lines than this share: unusable

  /// Empty if consistent, else the reason (names the field).
  std::string validate() const;
  /// R_b_s from axis_perm / axis_sign.
  Eigen::Matrix3d axisRotation() const;
  /// True if any column is named by header text (which needs has_header).
  bool needsHeader() const;
};

ImuCsvFormat eurocFormat();
ImuCsvFormat vn310Format(bool compensated = false);
/// A preset by name ("euroc", "vn310", "vn310-compensated"); nullopt if unknown.
std::optional<ImuCsvFormat> imuCsvPreset(const std::string& name);
std::vector<std::string> imuCsvPresetNames();

}  // namespace canyon::imu

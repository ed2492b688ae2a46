#include "imu/imu_csv_format.h"

#include <Eigen/LU>

namespace canyon::imu {

std::string ImuCsvFormat::validate() const {
  std::array<bool, 3> used{false, false, false};
  for (int i = 0; i < 3; ++i) {
    const int p = axis_perm[static_cast<std::size_t>(i)];
    const int s = axis_sign[static_cast<std::size_t>(i)];
    if (p < 0 || p > 2 || used[static_cast<std::size_t>(p)]) return "axis_perm: not a permutation of 0, 1, 2";
    used[static_cast<std::size_t>(p)] = true;
    if (s != 1 && s != -1) return "axis_sign: each entry must be +1 or -1";
  }
  if (axisRotation().determinant() < 0.0) return "axis_perm/axis_sign: mirrored axes (determinant -1)";
  if (nominal_rate_hz < 0.0) return "nominal_rate_hz: negative";
  if (!(gap_factor > 1.0)) return "gap_factor: must exceed 1";
  if (!(max_bad_fraction >= 0.0 && max_bad_fraction <= 1.0)) return "max_bad_fraction: not in [0, 1]";
  if (needsHeader() && !has_header) return "columns named by header text but has_header is false";
  return {};
}

Eigen::Matrix3d ImuCsvFormat::axisRotation() const {
  Eigen::Matrix3d R = Eigen::Matrix3d::Zero();
  for (int i = 0; i < 3; ++i) {
    const int p = axis_perm[static_cast<std::size_t>(i)];
    if (p >= 0 && p <= 2) R(i, p) = axis_sign[static_cast<std::size_t>(i)];
  }
  return R;
}

bool ImuCsvFormat::needsHeader() const {
  bool named = !time.name.empty() || (week && !week->name.empty());
  for (const auto& c : gyro) named = named || !c.name.empty();
  for (const auto& c : accel) named = named || !c.name.empty();
  return named;
}

ImuCsvFormat eurocFormat() {
  ImuCsvFormat f;
  f.name = "euroc";
  return f;  // the defaults are the EuRoC layout
}

ImuCsvFormat vn310Format(bool compensated) {
  ImuCsvFormat f;
  f.name = compensated ? "vn310-compensated" : "vn310";
  f.comment_prefix.clear();
  f.has_header = true;
  f.week = CsvColumn::named("Time::GpsWeek");
  f.time = CsvColumn::named("Time::GpsTow");
  f.time_unit = TimeUnit::kNanoseconds;
  const std::string g = compensated ? "IMU::AngularRate::" : "IMU::UncompGyro::";
  const std::string a = compensated ? "IMU::Accel::" : "IMU::UncompAccel::";
  f.gyro = {CsvColumn::named(g + "X"), CsvColumn::named(g + "Y"), CsvColumn::named(g + "Z")};
  f.accel = {CsvColumn::named(a + "X"), CsvColumn::named(a + "Y"), CsvColumn::named(a + "Z")};
  f.axis_sign = {1, -1, -1};  // FRD -> FLU
  f.nominal_rate_hz = 50.0;
  return f;
}

std::optional<ImuCsvFormat> imuCsvPreset(const std::string& name) {
  if (name == "euroc") return eurocFormat();
  if (name == "vn310") return vn310Format(false);
  if (name == "vn310-compensated") return vn310Format(true);
  return std::nullopt;
}

std::vector<std::string> imuCsvPresetNames() { return {"euroc", "vn310", "vn310-compensated"}; }

}  // namespace canyon::imu

#include "imu/mechanization.h"

#include "imu/so3.h"

namespace canyon::imu {

Strapdown::Strapdown(const LocalLevelFrame& frame, const NavState& initial, const ImuBias& bias, bool earth_rotation)
    : frame_(frame),
      x_(initial),
      bias_(bias),
      omega_(earth_rotation ? frame.omegaIe() : Eigen::Vector3d::Zero()) {}

void Strapdown::step(const ImuSample& a, const ImuSample& b) {
  const double dt = static_cast<double>(b.stamp_ns - a.stamp_ns) * 1e-9;
  const Eigen::Matrix3d R_a = x_.q_w_b.toRotationMatrix();
  const Eigen::Vector3d w_mid = 0.5 * (a.gyro_b + b.gyro_b) - bias_.gyro;
  const Eigen::Matrix3d R_b = expSO3(-omega_ * dt) * R_a * expSO3(w_mid * dt);

  const Eigen::Vector3d f_a = R_a * (a.accel_b - bias_.accel);
  const Eigen::Vector3d f_b = R_b * (b.accel_b - bias_.accel);
  const Eigen::Vector3d& v_a = x_.v_w;
  const Eigen::Vector3d acc_a = f_a + frame_.gravity(x_.p_w) - 2.0 * omega_.cross(v_a);
  const Eigen::Vector3d v_mid = v_a + 0.5 * dt * acc_a;
  const Eigen::Vector3d p_mid = x_.p_w + 0.5 * dt * v_a;
  const Eigen::Vector3d acc = 0.5 * (f_a + f_b) + frame_.gravity(p_mid) - 2.0 * omega_.cross(v_mid);

  const Eigen::Vector3d v_b = v_a + acc * dt;
  x_.p_w += 0.5 * (v_a + v_b) * dt;
  x_.v_w = v_b;
  x_.q_w_b = Eigen::Quaterniond(R_b).normalized();
  x_.stamp_ns = b.stamp_ns;
}

std::vector<NavState> mechanize(const LocalLevelFrame& frame, const NavState& initial, const ImuBias& bias,
                                const ImuSamples& samples, bool earth_rotation) {
  std::vector<NavState> out;
  if (samples.empty()) return out;
  Strapdown s(frame, initial, bias, earth_rotation);
  out.reserve(samples.size());
  out.push_back(s.state());
  for (std::size_t k = 1; k < samples.size(); ++k) {
    s.step(samples[k - 1], samples[k]);
    out.push_back(s.state());
  }
  return out;
}

bool propagate(const LocalLevelFrame& frame, const NavState& initial, const ImuBias& bias, const ImuSamples& samples,
               int64_t t_ns, NavState& out) {
  if (t_ns == initial.stamp_ns) {
    out = initial;
    return true;
  }
  const ImuSamples s = sliceImu(samples, initial.stamp_ns, t_ns);
  if (s.empty()) return false;
  Strapdown sd(frame, initial, bias);
  for (std::size_t k = 1; k < s.size(); ++k) sd.step(s[k - 1], s[k]);
  out = sd.state();
  return true;
}

}  // namespace canyon::imu

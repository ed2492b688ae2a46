#include "sim/gnss_error_model.h"

#include <algorithm>
#include <cmath>

#include "gnss/atmosphere.h"

namespace canyon::sim {

void ReceiverClock::step(double dt_s) {
  if (!spec_.enabled || dt_s <= 0.0) return;
  const double sq = std::sqrt(dt_s);
  const double w1 = rng_.normal(), w2 = rng_.normal();
  bias_ += drift_ * dt_s + spec_.phase_noise * sq * w1;
  drift_ += spec_.drift_noise * sq * w2;
}

double multipathSigma(double sigma_15, double el) {
  return sigma_15 * std::sin(15.0 * kDeg) / std::sin(std::max(el, 3.0 * kDeg));
}

double losCn0(const GnssThermalSpec& spec, double el, double offset_db) {
  const double x = 1.0 - std::sin(std::max(el, 0.0));
  return spec.cn0_zenith_dbhz - 15.0 * x * x + offset_db;
}

double noiseScale(const GnssThermalSpec& spec, double cn0_dbhz) {
  return std::sqrt(std::pow(10.0, (spec.cn0_zenith_dbhz - cn0_dbhz) / 10.0));
}

AtmosphereTruth::AtmosphereTruth(const GnssSpec& spec, const gnss::Klobuchar& klobuchar,
                                 const imu::LocalLevelFrame& frame, const Eigen::Vector3d& toward_base_w)
    : iono_(spec.ionosphere), tropo_(spec.troposphere), klob_(klobuchar), frame_(frame), dir_w_(toward_base_w) {}

double AtmosphereTruth::along(const Eigen::Vector3d& rx_e) const {
  const Eigen::Vector3d p = frame_.fromEcef(rx_e);
  return (p.x() * dir_w_.x() + p.y() * dir_w_.y()) * 1e-3;
}

double AtmosphereTruth::ionoL1(GpsTime t, const Eigen::Vector3d& rx_e, const Geodetic& rx, const AzEl& azel) const {
  if (!iono_.enabled || azel.el <= 0.0) return 0.0;
  const double e = azel.el / kPi;  // semicircles
  const double obliquity = 1.0 + 16.0 * std::pow(0.53 - e, 3);
  const double gradient = iono_.gradient_mm_per_km * 1e-3 * along(rx_e);
  return iono_.scale * gnss::klobucharDelay(klob_, t, rx, azel) + obliquity * gradient;
}

double AtmosphereTruth::tropo(GpsTime t, const Eigen::Vector3d& rx_e, const Geodetic& rx, const AzEl& azel) const {
  if (!tropo_.enabled || azel.el <= 0.0) return 0.0;
  double m_dry = 0.0, m_wet = 0.0;
  gnss::niellMapping(t, rx, azel.el, m_dry, m_wet);
  const double extra = tropo_.zenith_wet_error_m + tropo_.gradient_mm_per_km * 1e-3 * along(rx_e);
  return gnss::tropoDelay(t, rx, azel) + m_wet * extra;
}

}  // namespace canyon::sim

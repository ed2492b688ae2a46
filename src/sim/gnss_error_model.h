#pragma once
// Error sources of the simulated GNSS observations (magnitudes from scenario.gnss):
//  - ReceiverClock: offset and drift, a two-state random walk integrated exactly over each step
//    (offset += drift dt + q_phase sqrt(dt) w1, drift += q_drift sqrt(dt) w2).
//  - GaussMarkov: first-order, unit variance, x' = a x + sqrt(1 - a^2) w, a = exp(-dt / tau);
//    the multipath of a signal is sigma(el) x with sigma(el) = sigma_15 sin 15 deg / sin el.
//  - AtmosphereTruth: the "true" delays. Ionosphere: scale x Klobuchar (the nav file's GPS
//    coefficients, else defaultKlobuchar()) plus a zenith gradient along the rover-base
//    direction mapped with the Klobuchar obliquity 1 + 16 (0.53 - E)^3. Troposphere: canyon's
//    Saastamoinen + Niell model plus (zenith wet error + gradient) x the Niell wet mapping.
//    The gradients make the rover-base difference of the zenith delays gradient x baseline;
//    everything else is common to both receivers up to the model's own variation.
//  - C/N0: cn0_zenith - 15 (1 - sin el)^2 dB (about 36 dB-Hz at 5 deg) plus the signal's
//    offset, less the NLOS / diffraction losses; thermal noise sigmas scale with
//    sqrt(10^((cn0_zenith - cn0) / 10)) (noise variance inversely proportional to C/N0).
#include <Eigen/Core>

#include "common/geodesy.h"
#include "common/time.h"
#include "gnss/ephemeris.h"
#include "imu/earth_model.h"
#include "sim/random.h"
#include "sim/scenario.h"

namespace canyon::sim {

class ReceiverClock {
 public:
  ReceiverClock(const GnssClockSpec& spec, double bias_s, double drift_sps, uint64_t seed)
      : spec_(spec), bias_(spec.enabled ? bias_s : 0.0), drift_(spec.enabled ? drift_sps : 0.0), rng_(seed) {}
  void step(double dt_s);
  double bias() const { return bias_; }    ///< s
  double drift() const { return drift_; }  ///< s/s

 private:
  GnssClockSpec spec_;
  double bias_, drift_;
  Rng rng_;
};

class GaussMarkov {
 public:
  /// Starts in the stationary distribution.
  void start(Rng& rng) { x_ = rng.normal(); }
  void step(double a, Rng& rng) { x_ = a * x_ + std::sqrt(1.0 - a * a) * rng.normal(); }
  double value() const { return x_; }

 private:
  double x_ = 0.0;
};

/// sigma_15 scaled to elevation el (rad), limited at 3 deg.
double multipathSigma(double sigma_15, double el);
/// C/N0 of a line-of-sight signal at elevation el (rad) before losses, dB-Hz.
double losCn0(const GnssThermalSpec& spec, double el, double offset_db);
/// Factor on the zenith thermal-noise sigmas at a C/N0.
double noiseScale(const GnssThermalSpec& spec, double cn0_dbhz);

class AtmosphereTruth {
 public:
  /// `toward_base_w`: horizontal unit vector from the origin toward the base (world frame).
  AtmosphereTruth(const GnssSpec& spec, const gnss::Klobuchar& klobuchar, const imu::LocalLevelFrame& frame,
                  const Eigen::Vector3d& toward_base_w);
  /// Ionospheric group delay at GPS L1 (scale to f by (f_L1 / f)^2), m.
  double ionoL1(GpsTime t, const Eigen::Vector3d& rx_e, const Geodetic& rx, const AzEl& azel) const;
  /// Slant tropospheric delay, m.
  double tropo(GpsTime t, const Eigen::Vector3d& rx_e, const Geodetic& rx, const AzEl& azel) const;

 private:
  double along(const Eigen::Vector3d& rx_e) const;  ///< km from the origin toward the base
  GnssIonoSpec iono_;
  GnssTropoSpec tropo_;
  gnss::Klobuchar klob_;
  imu::LocalLevelFrame frame_;
  Eigen::Vector3d dir_w_;
};

}  // namespace canyon::sim

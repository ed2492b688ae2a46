// GLONASS broadcast orbit: numerical integration of the PZ-90 equations of motion in the
// rotating Earth-fixed frame (GLONASS ICD edition 5.1, A.3.1.2), with the broadcast
// luni-solar acceleration held constant over the interval:
//   r'' = -mu r / |r|^3 + J2 term + w^2 (x, y, 0) + 2 w (y', -x', 0) + a_ls
//   J2 term: -3/2 J2 mu ae^2 / |r|^5 (x (1 - 5 z^2/r^2), y (1 - 5 z^2/r^2), z (3 - 5 z^2/r^2))
// PZ-90.11 and WGS-84 agree to a few centimetres; no frame transformation is applied.
#include <cmath>

#include "gnss/satellite_state.h"

namespace canyon::gnss {
namespace {

constexpr double kMu = 3.9860044e14;       ///< m^3/s^2 (ICD 5.1: 398600.4418 km^3/s^2)
constexpr double kAe = 6378136.0;          ///< m
constexpr double kJ2 = 1.0826257e-3;       ///< second zonal harmonic
constexpr double kOmega = 7.292115e-5;     ///< rad/s
constexpr double kMaxStep_s = 60.0;
constexpr double kSigma_m = 5.0;           ///< assumed broadcast orbit+clock error

using State = Eigen::Matrix<double, 6, 1>;

State derivative(const State& x, const Eigen::Vector3d& a_ls) {
  const Eigen::Vector3d p = x.head<3>(), v = x.tail<3>();
  const double r2 = p.squaredNorm();
  const double r = std::sqrt(r2);
  const double g = -kMu / (r2 * r);
  const double j = -1.5 * kJ2 * kMu * kAe * kAe / (r2 * r2 * r);
  const double z5 = 5.0 * p.z() * p.z() / r2;
  const double w2 = kOmega * kOmega;
  State d;
  d.head<3>() = v;
  d(3) = g * p.x() + j * p.x() * (1.0 - z5) + w2 * p.x() + 2.0 * kOmega * v.y() + a_ls.x();
  d(4) = g * p.y() + j * p.y() * (1.0 - z5) + w2 * p.y() - 2.0 * kOmega * v.x() + a_ls.y();
  d(5) = g * p.z() + j * p.z() * (3.0 - z5) + a_ls.z();
  return d;
}

}  // namespace

SatState glonassState(const GlonassEphemeris& eph, GpsTime t) {
  const double span = t - eph.toe;
  const double steps = std::ceil(std::fabs(span) / kMaxStep_s);
  const double h = steps > 0.0 ? span / steps : 0.0;
  State x;
  x << eph.pos, eph.vel;
  for (double k = 0.0; k < steps; k += 1.0) {
    // Classical 4th-order Runge-Kutta.
    const State k1 = derivative(x, eph.acc);
    const State k2 = derivative(x + 0.5 * h * k1, eph.acc);
    const State k3 = derivative(x + 0.5 * h * k2, eph.acc);
    const State k4 = derivative(x + h * k3, eph.acc);
    x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  SatState s;
  s.pos = x.head<3>();
  s.vel = x.tail<3>();
  // dt_sv = -tau_n + gamma_n (t - toe) (ICD 3.3.3; RINEX prints -tau_n, the reader negates it).
  s.clock_s = -eph.tau_n + eph.gamma_n * span;
  s.clock_drift = eph.gamma_n;
  s.variance_m2 = kSigma_m * kSigma_m;
  s.health = eph.health;
  s.freq_channel = eph.freq_channel;
  return s;
}

}  // namespace canyon::gnss

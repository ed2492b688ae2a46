// Broadcast Kepler orbits: IS-GPS-200 Table 20-IV (also Galileo OS SIS ICD 5.1.1, QZSS IS-QZSS,
// BDS-SIS-ICD 5.2.4.12) with each system's GM and Earth rotation rate.
//
// Velocity and clock drift are the analytic time derivatives of the same expressions (checked
// against central differences of position in the tests), so a Doppler model sees exactly the
// derivative of the range model.
#include <cmath>

#include <Eigen/Geometry>

#include "common/geodesy.h"
#include "gnss/nav_records.h"
#include "gnss/satellite_state.h"

namespace canyon::gnss {
namespace {

struct SystemConstants {
  double mu;       ///< m^3/s^2
  double omega_e;  ///< rad/s
};

SystemConstants constantsFor(System s) {
  switch (s) {
    case System::GAL: return {3.986004418e14, 7.2921151467e-5};  // OS SIS ICD 5.1.1
    case System::BDS: return {3.986004418e14, 7.292115e-5};      // BDS-SIS-ICD (CGCS2000)
    default: return {3.986005e14, 7.2921151467e-5};              // IS-GPS-200, IS-QZSS
  }
}

/// Eccentric anomaly from M = E - e sin E (Newton; converges in < 6 steps for e < 0.1).
double eccentricAnomaly(double m, double e) {
  double ecc = m;
  for (int k = 0; k < 30; ++k) {
    const double d = (ecc - e * std::sin(ecc) - m) / (1.0 - e * std::cos(ecc));
    ecc -= d;
    if (std::fabs(d) < 1e-14) break;
  }
  return ecc;
}

constexpr double kDefaultSigma_m = 500.0;  // no SISA given (Galileo NAPA, blank field)
// GPS, QZSS and BeiDou write the URA as metres; 0.0 is what many receivers and converters
// write for URA index 0 (best accuracy, upper bound 2.4 m, IS-GPS-200 20.3.3.3.1.3), so it
// is not "missing". Treating it as missing (500 m) made every such satellite weightless.
constexpr double kUraIndex0_m = 2.4;

double orbitSigma(const KeplerEphemeris& eph) {
  if (eph.accuracy_m > 0.0) return eph.accuracy_m;
  const bool ura_system = eph.sat.sys == System::GPS || eph.sat.sys == System::QZS ||
                          eph.sat.sys == System::BDS;
  return ura_system && eph.accuracy_m == 0.0 ? kUraIndex0_m : kDefaultSigma_m;
}

}  // namespace

SatState keplerState(const KeplerEphemeris& eph, GpsTime t) {
  const auto [mu, we] = constantsFor(eph.sat.sys);
  const double a = eph.sqrt_a * eph.sqrt_a;
  const double e = eph.e;
  const double tk = t - eph.toe;
  const double n = std::sqrt(mu / (a * a * a)) + eph.delta_n;
  const double ecc = eccentricAnomaly(eph.m0 + n * tk, e);
  const double sin_e = std::sin(ecc), cos_e = std::cos(ecc);
  const double den = 1.0 - e * cos_e;
  const double sq = std::sqrt(1.0 - e * e);
  // True anomaly v, argument of latitude phi = v + omega, second-harmonic corrections.
  const double phi = std::atan2(sq * sin_e, cos_e - e) + eph.omega;
  const double s2 = std::sin(2.0 * phi), c2 = std::cos(2.0 * phi);
  const double u = phi + eph.cus * s2 + eph.cuc * c2;
  const double r = a * den + eph.crs * s2 + eph.crc * c2;
  const double inc = eph.i0 + eph.idot * tk + eph.cis * s2 + eph.cic * c2;
  // Rates: dE/dt = n / (1 - e cos E), dv/dt = sqrt(1 - e^2) dE/dt / (1 - e cos E).
  const double e_dot = n / den;
  const double phi_dot = sq * e_dot / den;
  const double u_dot = phi_dot * (1.0 + 2.0 * (eph.cus * c2 - eph.cuc * s2));
  const double r_dot = a * e * sin_e * e_dot + 2.0 * phi_dot * (eph.crs * c2 - eph.crc * s2);
  const double inc_dot = eph.idot + 2.0 * phi_dot * (eph.cis * c2 - eph.cic * s2);
  // Position and velocity in the orbital plane.
  const double xp = r * std::cos(u), yp = r * std::sin(u);
  const double xp_dot = r_dot * std::cos(u) - r * u_dot * std::sin(u);
  const double yp_dot = r_dot * std::sin(u) + r * u_dot * std::cos(u);

  // Longitude of the ascending node: Omega0 + (Omegadot - we) tk - we toe, toe in seconds of
  // the system's week. BeiDou GEO: the node is kept inertial (no -we tk) and the orbit is rotated
  // to ECEF afterwards: R_Z(we tk) R_X(-5 deg) (BDS-SIS-ICD 5.2.4.12).
  const bool geo = isBdsGeo(eph.sat);
  const double toe_sow = eph.toe - nav::systemWeekStart(eph.sat.sys, nav::systemWeek(eph.sat.sys, eph.toe));
  const double node_rate = geo ? eph.omega_dot : eph.omega_dot - we;
  const double node = eph.omega0 + node_rate * tk - we * toe_sow;
  const double sn = std::sin(node), cn = std::cos(node), si = std::sin(inc), ci = std::cos(inc);
  Eigen::Vector3d p(xp * cn - yp * ci * sn, xp * sn + yp * ci * cn, yp * si);
  Eigen::Vector3d v(xp_dot * cn - yp_dot * ci * sn + yp * si * sn * inc_dot - node_rate * p.y(),
                    xp_dot * sn + yp_dot * ci * cn - yp * si * cn * inc_dot + node_rate * p.x(),
                    yp_dot * si + yp * ci * inc_dot);
  if (geo) {
    // R_X(phi) = [1 0 0; 0 cos sin; 0 -sin cos] with phi = -5 deg; R_Z(th) likewise.
    const double c5 = std::cos(-5.0 * kDeg), s5 = std::sin(-5.0 * kDeg);
    Eigen::Matrix3d rx;
    rx << 1, 0, 0, 0, c5, s5, 0, -s5, c5;
    const double th = we * tk, ct = std::cos(th), st = std::sin(th);
    Eigen::Matrix3d rz, rz_dot;
    rz << ct, st, 0, -st, ct, 0, 0, 0, 1;
    rz_dot << -st, ct, 0, -ct, -st, 0, 0, 0, 0;
    rz_dot *= we;
    const Eigen::Vector3d pg = rx * p;
    v = rz * (rx * v) + rz_dot * pg;
    p = rz * pg;
  }

  SatState s;
  s.pos = p;
  s.vel = v;
  // Clock: af0 + af1 dt + af2 dt^2 + F e sqrt(A) sin E, F = -2 sqrt(mu) / c^2 (IS-GPS-200
  // 20.3.3.3.3.1). dt uses the given time rather than t_sv; the difference is af1 * clock,
  // below 1e-14 s.
  const double f = -2.0 * std::sqrt(mu) / (kSpeedOfLight * kSpeedOfLight);
  const double dt = t - eph.toc;
  s.clock_s = eph.af0 + eph.af1 * dt + eph.af2 * dt * dt + f * e * eph.sqrt_a * sin_e;
  s.clock_drift = eph.af1 + 2.0 * eph.af2 * dt + f * e * eph.sqrt_a * cos_e * e_dot;
  const double sigma = orbitSigma(eph);
  s.variance_m2 = sigma * sigma;
  s.health = eph.health;
  s.tgd = eph.tgd;
  return s;
}

}  // namespace canyon::gnss

#include "gnss/atmosphere.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace canyon::gnss {
namespace {

double secondsOfDay(double s) {
  double t = std::fmod(s, 86400.0);
  if (t < 0.0) t += 86400.0;
  return t;
}

double poly3(const std::array<double, 4>& c, double x) {
  return c[0] + x * (c[1] + x * (c[2] + x * c[3]));
}

// Niell (1996), Table 3: coefficients at latitudes 15, 30, 45, 60, 75 deg.
constexpr std::array<std::array<double, 5>, 3> kDryAvg{{
    {1.2769934e-3, 1.2683230e-3, 1.2465397e-3, 1.2196049e-3, 1.2045996e-3},
    {2.9153695e-3, 2.9152299e-3, 2.9288445e-3, 2.9022565e-3, 2.9024912e-3},
    {62.610505e-3, 62.837393e-3, 63.721774e-3, 63.824265e-3, 64.258455e-3},
}};
constexpr std::array<std::array<double, 5>, 3> kDryAmp{{
    {0.0, 1.2709626e-5, 2.6523662e-5, 3.4000452e-5, 4.1202191e-5},
    {0.0, 2.1414979e-5, 3.0160779e-5, 7.2562722e-5, 11.723375e-5},
    {0.0, 9.0128400e-5, 4.3497037e-5, 84.795348e-5, 170.37206e-5},
}};
constexpr std::array<std::array<double, 5>, 3> kWet{{
    {5.8021897e-4, 5.6794847e-4, 5.8118019e-4, 5.9727542e-4, 6.1641693e-4},
    {1.4275268e-3, 1.5138625e-3, 1.4572752e-3, 1.5007428e-3, 1.7599082e-3},
    {4.3472961e-2, 4.6729510e-2, 4.3908931e-2, 4.4626982e-2, 5.4736038e-2},
}};
constexpr double kHtA = 2.53e-5, kHtB = 5.49e-3, kHtC = 1.14e-3;  // height correction

// Linear interpolation of a 5-entry table over |lat| in [15, 75] deg (constant outside).
double interpLat(const std::array<double, 5>& tab, double abs_lat_deg) {
  const double x = std::clamp((abs_lat_deg - 15.0) / 15.0, 0.0, 4.0);
  const int i = std::min(static_cast<int>(x), 3);
  const double f = x - i;
  return tab[static_cast<size_t>(i)] * (1.0 - f) + tab[static_cast<size_t>(i) + 1] * f;
}

// Marini (1972) continued fraction normalised to 1 at zenith (Herring 1992 form).
double marini(double sin_el, double a, double b, double c) {
  return (1.0 + a / (1.0 + b / (1.0 + c))) / (sin_el + a / (sin_el + b / (sin_el + c)));
}

double dayOfYear(GpsTime t) {
  const CalendarTime c = t.calendar();
  const auto d = daysFromCivil(c.year, c.month, c.day) - daysFromCivil(c.year, 1, 1);
  return static_cast<double>(d) + 1.0 + (c.hour + (c.minute + c.second / 60.0) / 60.0) / 24.0;
}

}  // namespace

double klobucharDelay(const Klobuchar& k, GpsTime t, const Geodetic& rx, const AzEl& azel) {
  if (!k.valid || azel.el <= 0.0) return 0.0;
  // Angles in semicircles as in the ICD.
  const double e = azel.el / kPi;
  const double psi = 0.0137 / (e + 0.11) - 0.022;  // Earth-centred angle to the pierce point
  const double phi_i = std::clamp(rx.lat / kPi + psi * std::cos(azel.az), -0.416, 0.416);
  const double lam_i = rx.lon / kPi + psi * std::sin(azel.az) / std::cos(phi_i * kPi);
  const double phi_m = phi_i + 0.064 * std::cos((lam_i - 1.617) * kPi);  // geomagnetic latitude
  const double t_local = secondsOfDay(4.32e4 * lam_i + t.tow());
  const double f = 1.0 + 16.0 * std::pow(0.53 - e, 3.0);  // obliquity factor
  const double amp = std::max(poly3(k.alpha, phi_m), 0.0);
  const double per = std::max(poly3(k.beta, phi_m), 72000.0);
  const double x = 2.0 * kPi * (t_local - 50400.0) / per;
  double delay_s = 5e-9;
  if (std::abs(x) < 1.57) delay_s += amp * (1.0 - x * x / 2.0 + x * x * x * x / 24.0);
  return kSpeedOfLight * f * delay_s;
}

double klobucharDelayBds(const Klobuchar& k, GpsTime t, const Geodetic& rx, const AzEl& azel) {
  if (!k.valid || azel.el <= 0.0) return 0.0;
  constexpr double kR = 6378.0e3, kH = 375.0e3;
  const double ratio = kR / (kR + kH) * std::cos(azel.el);
  const double psi = kPi / 2.0 - azel.el - std::asin(ratio);
  const double sin_phi = std::sin(rx.lat) * std::cos(psi) +
                         std::cos(rx.lat) * std::sin(psi) * std::cos(azel.az);
  const double phi_m = std::asin(std::clamp(sin_phi, -1.0, 1.0));
  const double lam_m =
      rx.lon + std::asin(std::clamp(std::sin(psi) * std::sin(azel.az) / std::cos(phi_m), -1.0, 1.0));
  int week = 0;
  double sow = 0.0;
  t.bdt(week, sow);
  const double t_local = secondsOfDay(sow + lam_m * 43200.0 / kPi);
  const double x = std::abs(phi_m / kPi);
  const double a2 = std::max(poly3(k.alpha, x), 0.0);
  const double a4 = std::clamp(poly3(k.beta, x), 72000.0, 172800.0);
  double iz = 5e-9;
  if (std::abs(t_local - 50400.0) < a4 / 4.0) iz += a2 * std::cos(2.0 * kPi * (t_local - 50400.0) / a4);
  return kSpeedOfLight * iz / std::sqrt(1.0 - ratio * ratio);
}

void saastamoinenZenith(const Geodetic& rx, double humidity, double& zhd, double& zwd) {
  const double h = std::clamp(rx.h, -500.0, 10000.0);
  const double p = 1013.25 * std::pow(1.0 - 2.2557e-5 * h, 5.2568);       // hPa
  const double temp = 15.0 - 6.5e-3 * h + 273.16;                          // K
  const double e = 6.108 * std::clamp(humidity, 0.0, 1.0) *
                   std::exp((17.15 * temp - 4684.0) / (temp - 38.45));     // hPa
  zhd = 0.0022768 * p / (1.0 - 0.00266 * std::cos(2.0 * rx.lat) - 0.00028 * h * 1e-3);
  zwd = 0.002277 * (1255.0 / temp + 0.05) * e;
}

void niellMapping(GpsTime t, const Geodetic& rx, double el, double& m_dry, double& m_wet) {
  const double sin_el = std::sin(std::max(el, 1e-3));
  const double abs_lat = std::abs(rx.lat) / kDeg;
  double doy = dayOfYear(t);
  if (rx.lat < 0.0) doy += 365.25 / 2.0;
  const double season = std::cos(2.0 * kPi * (doy - 28.0) / 365.25);
  std::array<double, 3> dry{}, wet{};
  for (size_t i = 0; i < 3; ++i) {
    dry[i] = interpLat(kDryAvg[i], abs_lat) - interpLat(kDryAmp[i], abs_lat) * season;
    wet[i] = interpLat(kWet[i], abs_lat);
  }
  const double h_km = rx.h * 1e-3;
  m_dry = marini(sin_el, dry[0], dry[1], dry[2]) +
          (1.0 / sin_el - marini(sin_el, kHtA, kHtB, kHtC)) * h_km;
  m_wet = marini(sin_el, wet[0], wet[1], wet[2]);
}

double tropoDelay(GpsTime t, const Geodetic& rx, const AzEl& azel, double humidity) {
  if (azel.el <= 0.0 || rx.h < -500.0 || rx.h > 10000.0) return 0.0;
  double zhd = 0, zwd = 0, md = 0, mw = 0;
  saastamoinenZenith(rx, humidity, zhd, zwd);
  niellMapping(t, rx, azel.el, md, mw);
  return zhd * md + zwd * mw;
}

double geometricRange(const Eigen::Vector3d& sat_e, const Eigen::Vector3d& rx_e) {
  return (sat_e - rx_e).norm() +
         kOmegaEarth * (sat_e.x() * rx_e.y() - sat_e.y() * rx_e.x()) / kSpeedOfLight;
}

double geometricRangeRate(const Eigen::Vector3d& sat_e, const Eigen::Vector3d& sat_vel_e,
                          const Eigen::Vector3d& rx_e, const Eigen::Vector3d& rx_vel_e) {
  const Eigen::Vector3d u = (sat_e - rx_e).normalized();
  const double sagnac = sat_vel_e.x() * rx_e.y() + sat_e.x() * rx_vel_e.y() -
                        sat_vel_e.y() * rx_e.x() - sat_e.y() * rx_vel_e.x();
  return u.dot(sat_vel_e - rx_vel_e) + kOmegaEarth * sagnac / kSpeedOfLight;
}

}  // namespace canyon::gnss

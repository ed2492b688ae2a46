#include "gnss/ephemeris.h"

#include <algorithm>
#include <tuple>

namespace canyon::gnss {
namespace {

// Every field, so that sorting is total and "duplicate" means identical in all of them.
// Satellite and toe lead the key (the order sortAndDedup() promises).
auto key(const KeplerEphemeris& e) {
  return std::make_tuple(e.sat, e.toe, e.toc, e.ttr, e.week, e.toe_s, e.af0, e.af1, e.af2, e.sqrt_a,
                         e.e, e.i0, e.omega0, e.omega, e.m0, e.delta_n, e.idot, e.omega_dot, e.cuc,
                         e.cus, e.crc, e.crs, e.cic, e.cis, e.tgd, e.iode, e.iodc, e.health,
                         e.accuracy_m, e.code, e.fit_interval_h, e.l2p_flag);
}

auto key(const GlonassEphemeris& g) {
  return std::make_tuple(g.sat, g.toe, g.tof, g.freq_channel, g.health, g.age_days, g.pos.x(),
                         g.pos.y(), g.pos.z(), g.vel.x(), g.vel.y(), g.vel.z(), g.acc.x(), g.acc.y(),
                         g.acc.z(), g.tau_n, g.gamma_n);
}

template <typename T>
void sortUnique(std::vector<T>& v) {
  std::sort(v.begin(), v.end(), [](const T& a, const T& b) { return key(a) < key(b); });
  v.erase(std::unique(v.begin(), v.end(), [](const T& a, const T& b) { return key(a) == key(b); }),
          v.end());
}

bool isZero(const std::array<double, 3>& a) { return a[0] == 0.0 && a[1] == 0.0 && a[2] == 0.0; }

}  // namespace

void NavData::merge(const NavData& other) {
  kepler.insert(kepler.end(), other.kepler.begin(), other.kepler.end());
  glonass.insert(glonass.end(), other.glonass.begin(), other.glonass.end());
  // Header values: the first file that has them wins.
  if (!gps_iono.valid) gps_iono = other.gps_iono;
  if (!bds_iono.valid) bds_iono = other.bds_iono;
  if (isZero(gal_iono)) gal_iono = other.gal_iono;
  if (leap_seconds == 0) leap_seconds = other.leap_seconds;
  skipped_records += other.skipped_records;
}

void NavData::sortAndDedup() {
  sortUnique(kepler);
  sortUnique(glonass);
}

}  // namespace canyon::gnss

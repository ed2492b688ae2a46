// Choice of the broadcast record for a satellite and time.
//
// Validity windows |t - toe| (t is the transmission time):
//   GPS, QZSS  max(2 h, fit interval / 2): the fit interval (normally 4 h) is centred on toe;
//   Galileo    4 h: the nominal validity of a Galileo ephemeris; new sets come every 10 min, so
//              the window only matters across data gaps;
//   BeiDou     1 h: sets come hourly;
//   GLONASS    30 min: sets come every 30 min with toe at the middle of the interval.
// Within the window the nearest toe wins; on equal distance the record with toe <= t (already
// broadcast at t) wins. Health: GPS/Galileo/BeiDou/GLONASS need the whole health field zero;
// QZSS ignores bit 0 (L6 signal health, not the L1 signal the record describes).
// Galileo: records of the preferred message kind (I/NAV or F/NAV, data-source bits) win over
// nearer records of the other kind; see GalileoNav.
#include <cstdlib>
#include <limits>
#include <tuple>

#include "gnss/satellite_state.h"

namespace canyon::gnss {
namespace {

constexpr int64_t kHour_ns = 3600 * kNsPerSec;

int64_t windowNs(const KeplerEphemeris& e) {
  switch (e.sat.sys) {
    case System::GPS:
    case System::QZS: {
      const double half_fit_h = e.fit_interval_h > 0.0 && e.fit_interval_h < 1e3 ? e.fit_interval_h / 2 : 0.0;
      return half_fit_h > 2.0 ? static_cast<int64_t>(half_fit_h * 3600.0) * kNsPerSec : 2 * kHour_ns;
    }
    case System::GAL: return 4 * kHour_ns;
    case System::BDS: return kHour_ns;
    default: return -1;
  }
}

bool healthy(const KeplerEphemeris& e) {
  return e.sat.sys == System::QZS ? (e.health & ~1) == 0 : e.health == 0;
}

/// 0 when the record is of the preferred Galileo message kind (always 0 for other systems).
int galileoRank(const KeplerEphemeris& e, GalileoNav pref) {
  if (e.sat.sys != System::GAL) return 0;
  const bool inav = (e.code & 0b101) != 0;  // bit 0 I/NAV E1-B, bit 2 I/NAV E5b-I
  const bool fnav = (e.code & 0b010) != 0;  // bit 1 F/NAV E5a-I
  return (pref == GalileoNav::PreferInav ? inav : fnav) ? 0 : 1;
}

/// Rank of a candidate: smaller is better. Tuple (kind rank, |t - toe|, toe after t).
template <typename Eph>
std::tuple<int, int64_t, int> score(const Eph& e, GpsTime t, int kind_rank) {
  return {kind_rank, std::llabs(t.ns - e.toe.ns), e.toe > t ? 1 : 0};
}

}  // namespace

const KeplerEphemeris* selectKepler(const NavData& nav, SatId sat, GpsTime t, bool allow_unhealthy,
                                    GalileoNav gal) {
  const KeplerEphemeris* best = nullptr;
  std::tuple<int, int64_t, int> best_score{std::numeric_limits<int>::max(), 0, 0};
  for (const auto& e : nav.kepler) {
    if (e.sat != sat || (!allow_unhealthy && !healthy(e))) continue;
    if (std::llabs(t.ns - e.toe.ns) > windowNs(e)) continue;
    const auto sc = score(e, t, galileoRank(e, gal));
    if (!best || sc < best_score) {
      best = &e;
      best_score = sc;
    }
  }
  return best;
}

const GlonassEphemeris* selectGlonass(const NavData& nav, SatId sat, GpsTime t, bool allow_unhealthy) {
  const GlonassEphemeris* best = nullptr;
  std::tuple<int, int64_t, int> best_score{std::numeric_limits<int>::max(), 0, 0};
  for (const auto& g : nav.glonass) {
    if (g.sat != sat || (!allow_unhealthy && g.health != 0)) continue;
    if (std::llabs(t.ns - g.toe.ns) > kHour_ns / 2) continue;
    const auto sc = score(g, t, 0);
    if (!best || sc < best_score) {
      best = &g;
      best_score = sc;
    }
  }
  return best;
}

std::optional<SatState> satelliteState(const NavData& nav, SatId sat, GpsTime t_tx, bool allow_unhealthy,
                                       GalileoNav gal) {
  switch (sat.sys) {
    case System::GLO:
      if (const auto* g = selectGlonass(nav, sat, t_tx, allow_unhealthy)) return glonassState(*g, t_tx);
      return std::nullopt;
    case System::SBS:
    case System::IRN: return std::nullopt;
    default:
      if (const auto* e = selectKepler(nav, sat, t_tx, allow_unhealthy, gal)) return keplerState(*e, t_tx);
      return std::nullopt;
  }
}

std::optional<int> glonassChannel(const NavData& nav, int slot) {
  for (const auto& g : nav.glonass)
    if (g.sat.sys == System::GLO && g.sat.prn == slot) return g.freq_channel;
  return std::nullopt;
}

}  // namespace canyon::gnss

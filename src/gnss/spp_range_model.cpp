// Pseudorange model: code selection, transmission time, satellite clock and group delay,
// ionosphere choice and model variances.
#include <algorithm>
#include <cmath>

#include "gnss/atmosphere.h"
#include "gnss/spp_range_model.h"

namespace canyon::gnss {
namespace {

constexpr double kFreqL1 = 1575.42e6;
constexpr double kFreqB1I = 1561.098e6;

double sq(double x) { return x * x; }

bool hasCode(const SignalObs& s) { return std::isfinite(s.code_m) && s.code_m > 0.0; }

const SignalObs* firstCode(const SatObs& so, char band, char attr = 0) {
  for (const auto& s : so.signals)
    if (s.band == band && (attr == 0 || s.attr == attr) && hasCode(s)) return &s;
  return nullptr;
}

// RINEX 3.01 wrote BeiDou B1I as band 1 (C1I, C1Q); from 3.02 it is band 2.
bool isBdsB1I(const SignalObs& s) {
  return s.band == '2' || (s.band == '1' && (s.attr == 'I' || s.attr == 'Q'));
}

}  // namespace

const SignalObs* selectSppSignal(const SatObs& so) {
  const SignalObs* s = nullptr;
  auto pick = [&](char band, char attr) {
    if (!s) s = firstCode(so, band, attr);
  };
  switch (so.sat.sys) {
    case System::GPS:
    case System::QZS:
      pick('1', 'C');
      pick('1', 0);
      break;
    case System::GAL:
      pick('1', 'C');
      pick('1', 'X');
      pick('1', 0);
      break;
    case System::BDS:
      pick('2', 'I');
      pick('2', 0);
      pick('1', 'I');  // RINEX 3.01 naming of B1I
      pick('1', 'Q');
      pick('1', 'P');  // B1C
      pick('1', 'X');
      pick('1', 'D');
      pick('1', 0);
      break;
    case System::GLO:
      pick('1', 'C');
      pick('1', 0);
      break;
    case System::SBS:
      pick('1', 'C');
      break;
    case System::IRN:
      pick('5', 0);
      break;
  }
  return s;
}

double signalFrequency(SatId sat, const SignalObs& sig, int glo_k) {
  if (sat.sys == System::BDS && isBdsB1I(sig)) return kFreqB1I;
  return carrierFrequency(sat.sys, sig.band, glo_k);
}

double groupDelay(SatId sat, const SignalObs& sig, const std::array<double, 2>& tgd,
                  bool galileo_fnav) {
  const double f = signalFrequency(sat, sig, 0);
  if (!(f > 0.0)) return 0.0;
  switch (sat.sys) {
    case System::GPS:
    case System::QZS:
      if (sig.band == '1') return tgd[0];
      if (sig.band == '2') return sq(kFreqL1 / f) * tgd[0];
      return 0.0;
    case System::GAL:
      if (sig.band == '1') return galileo_fnav ? tgd[0] : tgd[1];
      if (sig.band == '5') return sq(kFreqL1 / f) * tgd[0];
      if (sig.band == '7') return sq(kFreqL1 / f) * tgd[1];
      return 0.0;
    case System::BDS:
      if (isBdsB1I(sig)) return tgd[0];
      if (sig.band == '7' && (sig.attr == 'I' || sig.attr == 'Q' || sig.attr == 'X')) return tgd[1];
      return 0.0;
    default:
      return 0.0;
  }
}

std::optional<SppSatellitePrep> prepareSatellite(const SatObs& so, GpsTime t_rx, const NavData& nav,
                                                 std::string* why) {
  auto fail = [&](const char* msg) -> std::optional<SppSatellitePrep> {
    if (why) *why = msg;
    return std::nullopt;
  };
  const SignalObs* sig = selectSppSignal(so);
  if (!sig) return fail("no code observation");
  const double pr = sig->code_m;
  if (!(pr > 1e6 && pr < 1e8)) return fail("pseudorange out of range");
  GpsTime t_tx = t_rx - pr / kSpeedOfLight;
  std::optional<SatState> st = satelliteState(nav, so.sat, t_tx);
  // t_tx = t_rx - P/c - dt_s(t_tx): the clock changes by < 1e-11 s over the update, two passes.
  for (int it = 0; it < 2 && st; ++it) {
    t_tx = t_rx - pr / kSpeedOfLight - st->clock_s;
    st = satelliteState(nav, so.sat, t_tx);
  }
  if (!st) return fail("no usable ephemeris");
  if (!st->pos.allFinite() || !std::isfinite(st->clock_s)) return fail("bad satellite state");
  SppSatellitePrep p;
  p.sat = so.sat;
  p.sig = sig;
  p.freq_hz = signalFrequency(so.sat, *sig, st->freq_channel);
  if (!(p.freq_hz > 0.0)) return fail("unknown carrier frequency");
  bool fnav = false;
  if (so.sat.sys == System::GAL) {
    // RINEX data sources: bit 8 clocks for E5a,E1 (F/NAV), bit 9 for E5b,E1 (I/NAV).
    if (const KeplerEphemeris* e = selectKepler(nav, so.sat, t_tx))
      fnav = (e->code & (1 << 8)) != 0 || ((e->code & 2) != 0 && (e->code & (1 << 9)) == 0);
  }
  p.t_tx = t_tx;
  p.state = *st;
  p.pr_m = pr;
  p.pr_sat_corr_m = pr + kSpeedOfLight * (st->clock_s - groupDelay(so.sat, *sig, st->tgd, fnav));
  p.cn0_dbhz = sig->cn0_dbhz;
  return p;
}

double ionoDelay(const NavData& nav, SatId sat, double freq_hz, GpsTime t, const Geodetic& rx,
                 const AzEl& azel, double& variance_m2) {
  double d = 0.0;
  if (sat.sys == System::BDS && nav.bds_iono.valid) {
    d = klobucharDelayBds(nav.bds_iono, t, rx, azel) * sq(kFreqB1I / freq_hz);
  } else if (nav.gps_iono.valid) {
    d = klobucharDelay(nav.gps_iono, t, rx, azel) * sq(kFreqL1 / freq_hz);
  } else if (nav.bds_iono.valid) {
    d = klobucharDelayBds(nav.bds_iono, t, rx, azel) * sq(kFreqB1I / freq_hz);
  } else {
    variance_m2 = sq(5.0 * sq(kFreqL1 / freq_hz));
    return 0.0;
  }
  variance_m2 = sq(0.5 * d);
  return d;
}

double tropoVariance(double el) { return sq(0.3 / (std::sin(std::max(el, 0.0)) + 0.1)); }

}  // namespace canyon::gnss

#include "sim/gnss_receiver.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include "common/geodesy.h"
#include "gnss/atmosphere.h"
#include "gnss/satellite_state.h"
#include "gnss/spp_range_model.h"
#include "sim/gnss_constellation.h"
#include "sim/gnss_error_model.h"
#include "sim/gnss_signals.h"

namespace canyon::sim {
namespace {

using gnss::SatId;
using gnss::System;
constexpr double kFreqL1 = 1575.42e6;

struct SignalChannel {
  GaussMarkov mp_code, mp_phase;
  bool locked = false;
  double ambiguity = 0.0;  ///< cycles, integer
};

/// One satellite's records and channel state in one receiver.
struct SatChannel {
  SatId sat;
  gnss::NavData nav;  ///< this satellite's records only: selection stays cheap
  Rng rng{0};
  bool started = false;
  bool galileo_fnav = false;
  std::optional<SkyState> last_state;
  std::vector<SignalChannel> sig;
  GaussMarkov fade, reflection;  ///< C/N0 fading (all states) and reflection-loss variation
};

std::vector<SatChannel> makeChannels(const gnss::NavData& nav, const std::vector<std::string>& systems,
                                     uint64_t seed, const std::string& name) {
  std::map<SatId, gnss::NavData> per_sat;
  auto wanted = [&](System s) {
    const std::string c(1, gnss::systemChar(s));
    return std::find(systems.begin(), systems.end(), c) != systems.end() && !simSignals(s).empty();
  };
  for (const auto& e : nav.kepler)
    if (wanted(e.sat.sys)) per_sat[e.sat].kepler.push_back(e);
  for (const auto& g : nav.glonass)
    if (wanted(g.sat.sys)) per_sat[g.sat].glonass.push_back(g);
  std::vector<SatChannel> out;
  for (auto& [sat, n] : per_sat) {
    SatChannel c;
    c.sat = sat;
    c.nav = std::move(n);
    const uint64_t key = static_cast<uint64_t>(gnss::systemIndex(sat.sys)) * 256u + sat.prn;
    c.rng = Rng(deriveSeed(seed, "gnss." + name + ".sat", key));
    c.sig.resize(simSignals(sat.sys).size());
    out.push_back(std::move(c));
  }
  return out;
}

/// The same test as the SPP range model: is the Galileo clock from an F/NAV record?
bool galileoFnav(const gnss::NavData& nav, SatId sat, GpsTime t) {
  if (sat.sys != System::GAL) return false;
  const gnss::KeplerEphemeris* e = gnss::selectKepler(nav, sat, t);
  return e && ((e->code & (1 << 8)) != 0 || ((e->code & 2) != 0 && (e->code & (1 << 9)) == 0));
}

uint8_t ssiOf(double cn0) { return static_cast<uint8_t>(std::clamp(static_cast<int>(cn0 / 6.0), 1, 9)); }

}  // namespace

const char* skyStateName(SkyState s) {
  switch (s) {
    case SkyState::LOS: return "LOS";
    case SkyState::NLOS: return "NLOS";
    default: return "blocked";
  }
}

ReceiverOutput simulateReceiver(const World& world, const gnss::NavData& nav, const ReceiverSetup& setup,
                                const ProgressFn& progress) {
  const GnssSpec& g = world.scenario.gnss;
  const auto& bs = world.scenario.base_station;
  const double az_base = bs.azimuth_deg * kDeg;
  const Eigen::Vector3d toward_base(std::sin(az_base), std::cos(az_base), 0.0);
  const gnss::Klobuchar klob = nav.gps_iono.valid ? nav.gps_iono : defaultKlobuchar();
  const AtmosphereTruth atmosphere(g, klob, world.frame, toward_base);

  const int64_t period_ns = std::llround(1e9 / setup.rate_hz);
  const double dt = static_cast<double>(period_ns) * 1e-9;
  const auto epochs = static_cast<std::size_t>(std::llround(world.scenario.duration_s * setup.rate_hz));
  const double a_mp = std::exp(-dt / g.multipath.correlation_time_s);
  const double slip_p = g.cycle_slips.rate_per_min / 60.0 * dt;
  const double mask = g.elevation_mask_deg * kDeg;

  std::vector<SatChannel> channels = makeChannels(nav, g.systems, world.seed, setup.name);
  ReceiverClock clock(g.clock, setup.clock_bias_s, setup.clock_drift_sps,
                      deriveSeed(world.seed, "gnss." + setup.name + ".clock"));

  ReceiverOutput out;
  gnss::ObsHeader& h = out.obs.header;
  h.marker_name = setup.rover ? "ROVER" : "BASE";
  h.receiver_type = "CANYON SIM";
  h.antenna_type = "CANYON SIM";
  h.program = "canyon";
  h.approx_pos = setup.rover ? world.antennaEcef(0.0) : world.base_station_ecef;
  h.interval_s = dt;
  h.leap_seconds = leapSecondsAtGps(world.start);
  for (const auto& c : channels) {
    auto& types = h.obs_types[gnss::systemChar(c.sat.sys)];
    if (!types.empty()) continue;
    for (const SimSignal& s : simSignals(c.sat.sys))
      for (char kind : {'C', 'L', 'D', 'S'}) types.push_back(std::string{kind, s.band, s.attr});
  }
  for (const auto& e : nav.glonass) h.glonass_slots[e.sat.prn] = e.freq_channel;
  out.obs.epochs.reserve(epochs);

  for (std::size_t k = 0; k < epochs; ++k) {
    if (k > 0) clock.step(dt);
    const GpsTime t_tag{world.start.ns + static_cast<int64_t>(k) * period_ns};
    const double dtr = clock.bias(), ddtr = clock.drift();
    const GpsTime t_true = t_tag - dtr;
    // Receiver antenna at the true reception time (the vehicle stands still before t = 0).
    const double s = std::max(0.0, (t_tag - world.start) - dtr);
    Eigen::Vector3d rx_e = world.base_station_ecef, rx_v = Eigen::Vector3d::Zero();
    Eigen::Vector3d v_w = Eigen::Vector3d::Zero();
    if (setup.rover) {
      const BodyState b = world.trajectory.at(s);
      const Eigen::Vector3d& lever = g.antenna_lever_arm_b;
      rx_e = world.frame.toEcef(b.p_w_b + b.R_w_b * lever);
      v_w = b.v_w_b + b.R_w_b * b.w_wb_b.cross(lever);
      rx_v = world.frame.vecToEcef(v_w);
    }
    const Geodetic rx_geo = ecefToGeodetic(rx_e);
    const Eigen::Vector3d p_w = world.frame.fromEcef(rx_e);

    gnss::ObsEpoch epoch;
    epoch.time = t_tag;
    out.clock_bias_s.push_back(dtr);
    for (SatChannel& ch : channels) {
      // Light time: t_tx = t - rho / c; three passes converge far below a millimetre.
      std::optional<gnss::SatState> st = gnss::satelliteState(ch.nav, ch.sat, t_true - 0.075);
      for (int it = 0; it < 3 && st; ++it)
        st = gnss::satelliteState(ch.nav, ch.sat, t_true - gnss::geometricRange(st->pos, rx_e) / kSpeedOfLight);
      const AzEl azel = st ? azimuthElevation(rx_e, st->pos) : AzEl{};
      if (!st || azel.el <= 0.0) {
        for (auto& sc : ch.sig) sc.locked = false;
        ch.last_state.reset();
        continue;
      }
      const GpsTime t_tx = t_true - gnss::geometricRange(st->pos, rx_e) / kSpeedOfLight;
      if (!ch.started) {
        for (auto& sc : ch.sig) {
          sc.mp_code.start(ch.rng);
          sc.mp_phase.start(ch.rng);
        }
        ch.fade.start(ch.rng);
        ch.reflection.start(ch.rng);
        ch.galileo_fnav = galileoFnav(ch.nav, ch.sat, t_tx);
        ch.started = true;
      } else {
        for (auto& sc : ch.sig) {
          sc.mp_code.step(a_mp, ch.rng);
          sc.mp_phase.step(a_mp, ch.rng);
        }
        ch.fade.step(a_mp, ch.rng);
        ch.reflection.step(a_mp, ch.rng);
      }

      // Line of sight (rover in the city; the base stands in the open).
      SkyState state = SkyState::LOS;
      double excess = 0.0, excess_rate = 0.0;
      if (setup.rover) {
        const Eigen::Vector3d u_w = world.frame.R_w_e() * (st->pos - rx_e).normalized();
        if (world.city.blocked(p_w, u_w)) {
          state = SkyState::Blocked;
          if (g.nlos.enabled) {
            const auto refl = world.city.reflections(p_w, u_w, g.nlos.max_excess_m);
            if (!refl.empty()) {
              state = SkyState::NLOS;
              excess = refl.front().excess_m;
              // excess = 2 h (n.u) with h the receiver's distance from the facade plane.
              const Eigen::Vector3d& n = refl.front().normal_w;
              excess_rate = 2.0 * v_w.dot(n) * n.dot(u_w);
            }
          }
        }
      }
      const bool changed = ch.last_state && *ch.last_state != SkyState::Blocked && state != SkyState::Blocked &&
                           *ch.last_state != state;
      ch.last_state = state;
      // Always two draws, so the stream does not depend on the outcome.
      const double u_rand = ch.rng.uniform(), u_nlos = ch.rng.uniform();
      const bool slip = g.cycle_slips.enabled &&
                        (u_rand < slip_p || (changed && u_nlos < g.cycle_slips.nlos_probability));

      const double rho = gnss::geometricRange(st->pos, rx_e);
      const double rho_dot = gnss::geometricRangeRate(st->pos, st->vel, rx_e, rx_v);
      const double iono_l1 = atmosphere.ionoL1(t_true, rx_e, rx_geo, azel);
      const double tropo = atmosphere.tropo(t_true, rx_e, rx_geo, azel);
      double loss = -g.thermal_noise.fading_db * ch.fade.value();
      if (state == SkyState::NLOS)
        loss += std::max(0.0, g.nlos.attenuation_db + g.nlos.attenuation_spread_db * ch.reflection.value());
      if (state == SkyState::Blocked) loss = g.nlos.diffraction_db;

      gnss::SatObs so;
      so.sat = ch.sat;
      SkyRow row;
      row.t_ns = t_tag.ns;
      row.sat = ch.sat;
      row.el = azel.el;
      row.az = azel.az;
      row.state = state;
      row.excess_m = excess;
      const auto& signals = simSignals(ch.sat.sys);
      for (std::size_t i = 0; i < signals.size(); ++i) {
        SignalChannel& sc = ch.sig[i];
        gnss::SignalObs o;
        o.band = signals[i].band;
        o.attr = signals[i].attr;
        const double cn0 = losCn0(g.thermal_noise, azel.el, signals[i].cn0_offset_db) - loss;
        const double mp_c = g.multipath.enabled ? multipathSigma(g.multipath.code_sigma_m, azel.el) * sc.mp_code.value() : 0.0;
        const double mp_p =
            g.multipath.enabled ? multipathSigma(g.multipath.carrier_sigma_m, azel.el) * sc.mp_phase.value() : 0.0;
        const double ns = g.thermal_noise.enabled ? noiseScale(g.thermal_noise, cn0) : 0.0;
        const double n_code = ns * g.thermal_noise.code_sigma_m * ch.rng.normal();
        const double n_phase = ns * g.thermal_noise.carrier_sigma_m * ch.rng.normal();
        const double n_dop = ns * g.thermal_noise.doppler_sigma_mps * ch.rng.normal();
        const double slip_cycles = static_cast<double>(ch.rng.uniformInt(1, 20) * (ch.rng.bernoulli(0.5) ? 1 : -1));
        const double new_amb = static_cast<double>(ch.rng.uniformInt(-200000, 200000));
        if (i == 0) {
          row.cn0_dbhz = cn0;
          row.multipath_m = mp_c;
        }
        const bool tracked = azel.el >= mask && cn0 >= g.thermal_noise.cn0_min_dbhz;
        if (!tracked) {
          sc.locked = false;
          continue;
        }
        row.tracked = true;
        if (!sc.locked) {
          sc.ambiguity = new_amb;
          sc.locked = true;
          o.lli = k > 0 ? 1 : 0;  // (re)acquired after the start: the arc is new
        } else if (slip) {
          sc.ambiguity += slip_cycles;
          o.lli = 1;
        }
        const double f = gnss::signalFrequency(ch.sat, o, st->freq_channel);
        const double lambda = kSpeedOfLight / f;
        const double iono = iono_l1 * (kFreqL1 / f) * (kFreqL1 / f);
        const double gd = gnss::groupDelay(ch.sat, o, st->tgd, ch.galileo_fnav);
        const double common = rho + kSpeedOfLight * (dtr - st->clock_s) + tropo + excess;
        o.code_m = common + kSpeedOfLight * gd + iono + mp_c + n_code;
        o.phase_cyc = (common - iono + mp_p + n_phase) / lambda + sc.ambiguity;
        o.doppler_hz = -(rho_dot + kSpeedOfLight * (ddtr - st->clock_drift) + excess_rate + n_dop) / lambda;
        o.cn0_dbhz = std::round(cn0 * 1000.0) / 1000.0;
        o.ssi = ssiOf(cn0);
        so.signals.push_back(o);
      }
      if (setup.rover) out.sky.push_back(row);
      if (!so.signals.empty()) epoch.sats.push_back(std::move(so));
    }
    out.obs.epochs.push_back(std::move(epoch));
    if (progress && (k % 200 == 0 || k + 1 == epochs))
      progress("gnss " + setup.name, static_cast<double>(k + 1) / static_cast<double>(epochs));
  }
  return out;
}

}  // namespace canyon::sim

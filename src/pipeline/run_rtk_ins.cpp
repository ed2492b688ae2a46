#include "pipeline/run_rtk_ins.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include <fmt/format.h>

#include "common/progress.h"
#include "config/calibration_yaml.h"
#include "estimator/rtk_estimator.h"
#include "gnss/spp.h"
#include "imu/imu_csv_reader.h"
#include "imu/mechanization.h"
#include "pipeline/run_rtk.h"
#include "pipeline/run_spp.h"

namespace canyon::pipeline {
namespace {

Eigen::Vector3d parseVector(const std::string& text, const std::string& key) {
  std::stringstream ss(text);
  Eigen::Vector3d v;
  char c1 = 0, c2 = 0;
  if (!(ss >> v.x() >> c1 >> v.y() >> c2 >> v.z()) || c1 != ',' || c2 != ',' || !v.allFinite())
    throw UsageError(fmt::format("{}: '{}' is not x,y,z in metres", key, text));
  return v;
}

// Median interval of the rover epochs, s (1 s if fewer than two).
double nominalInterval(const std::vector<gnss::ObsEpoch>& epochs) {
  std::vector<double> d;
  for (std::size_t i = 1; i < epochs.size(); ++i)
    if (double x = epochs[i].time - epochs[i - 1].time; x > 0.0) d.push_back(x);
  if (d.empty()) return 1.0;
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  return d[d.size() / 2];
}


}  // namespace

InsInputs loadInsInputs(const SolveConfig& cfg, Diagnostics& diag) {
  if (cfg.input.imu.empty()) throw UsageError("mode " + cfg.mode + " needs IMU samples: give --imu FILE or --dataset DIR");
  const auto fmt = imu::imuCsvPreset(cfg.input.imu_format);
  if (!fmt) throw UsageError(fmt::format("input.imu_format: unknown preset '{}'", cfg.input.imu_format));
  InsInputs in;
  in.samples = imu::readImuCsv(cfg.input.imu, *fmt, diag).samples;
  if (in.samples.size() < 2) throw InputError(cfg.input.imu, 0, "fewer than two IMU samples");
  std::string calib = cfg.input.calib;
  if (calib.empty()) {  // beside a dataset's imu0/data.csv
    const auto guess = std::filesystem::path(cfg.input.imu).parent_path().parent_path() / "calib.yaml";
    if (std::filesystem::exists(guess)) calib = guess.string();
  }
  if (!calib.empty()) {
    in.calib = config::readCalibration(calib);
    in.have_calib = true;
  } else {
    std::fprintf(stderr, "canyon: note: no calib.yaml for %s: zero lever arm, default IMU noise (--set input.calib=FILE)\n",
                 cfg.input.imu.c_str());
  }
  return in;
}

estimator::InertialOptions inertialOptionsFor(const SolveConfig& cfg, const InsInputs& ins) {
  estimator::InertialOptions o = cfg.ins;
  if (ins.have_calib) {
    o.lever_arm_b = ins.calib.lever_arm_b;
    const ImuCalibration& c = ins.calib.imu;
    if (c.gyro_noise_density > 0 && c.accel_noise_density > 0 && c.gyro_random_walk > 0 && c.accel_random_walk > 0)
      o.noise = imu::noiseFromCalibration(c);
  }
  if (!cfg.lever_arm_b.empty()) o.lever_arm_b = parseVector(cfg.lever_arm_b, "ins.lever_arm_b");
  return o;
}

RunStats runRtkIns(const SolveConfig& cfg, const GnssInputs& in, const InsInputs& ins, SolutionWriter& out) {
  const Eigen::Vector3d base_pos = basePosition(cfg, in);
  estimator::RtkEstimator rtk(rtkOptionsFor(cfg), in.nav, base_pos);
  rtk.setGlonassChannels(in.rover.header.glonass_slots, in.base->header.glonass_slots);
  rtk.enableInertial(inertialOptionsFor(cfg, ins), ins.samples);
  gnss::BaseAligner aligner(in.base->epochs, cfg.pair_tolerance_s, cfg.rtk.max_age_s);
  SppStage spp_stage(cfg, in);
  const double dt_nom = nominalInterval(in.rover.epochs);
  const int64_t rate_step_ns = cfg.output_rate_hz > 0.0 ? std::llround(1e9 / cfg.output_rate_hz) : 0;

  RunStats st;
  std::optional<SolutionEpoch> last_written;  // the latest epoch solution (quality of the rate output)
  auto write = [&](const SolutionEpoch& e) {
    out.write(e);
    ++st.solutions;
    ++st.by_quality[static_cast<std::size_t>(e.quality)];
  };
  // IMU-rate lines strictly between the latest inertial state and t_next.
  auto writeRate = [&](GpsTime t_next) {
    const estimator::EpochState* s = rtk.latestState();
    if (!rate_step_ns || !s || !s->inertial || !last_written) return;
    const estimator::InertialModel& m = *rtk.inertial();
    const imu::NavState x0 = m.navState(*s);
    for (int64_t t = (s->time.ns / rate_step_ns + 1) * rate_step_ns; t < t_next.ns; t += rate_step_ns) {
      imu::NavState x;
      if (!imu::propagate(m.frame(), x0, estimator::InertialModel::bias(*s), ins.samples, t, x)) return;
      SolutionEpoch e = *last_written;
      e.time = GpsTime{t};
      e.pos = m.frame().toEcef(x.p_w);
      e.vel = m.R_e_w() * x.v_w;
      e.q_enu_body = x.q_w_b;
      write(e);
    }
  };
  auto writeResult = [&](const estimator::RtkEpochResult& r) {
    const SolutionEpoch e = toSolution(r);
    write(e);
    last_written = e;
  };

  Progress progress("rtk-ins", in.rover.epochs.size());
  std::optional<GpsTime> last_t;
  for (const auto& epoch : in.rover.epochs) {
    ++st.epochs;
    progress.update(st.epochs);
    const gnss::SppSolution spp = spp_stage.solve(epoch, in.nav);
    const GpsTime t = spp.valid ? receptionTime(spp) : epoch.time;
    // Bridge epochs missing from the rover file on the IMU alone.
    if (last_t && t - *last_t > 1.5 * dt_nom) {
      for (GpsTime tb = *last_t + dt_nom; t - tb > 0.5 * dt_nom; tb = tb + dt_nom) {
        writeRate(tb);
        const auto r = rtk.processImuOnly(tb);
        st.noteEvent(tb, r.restarted, r.note);
        if (!r.valid) break;
        writeResult(r);
        last_t = tb;
      }
    }
    writeRate(t);
    double age = 0.0;
    const gnss::ObsEpoch* base = aligner.pair(epoch.time, age);
    estimator::RtkEpochResult r;
    if (base && spp.valid) {
      rtk.setSatelliteScreen(sppScreen(cfg, spp));
      r = rtk.process(epoch, *base, age, spp.pos, spp.has_velocity ? std::optional<Eigen::Vector3d>(spp.vel) : std::nullopt, t);
      st.rejected_obs += static_cast<std::size_t>(r.rejected);
      st.noteRejections(t, r.rejections);
    } else {
      r = rtk.processImuOnly(t);
    }
    st.noteEvent(t, r.restarted, r.note);
    if (r.valid) {
      writeResult(r);
      last_t = t;
    } else if (spp.valid) {
      write(toSolutionEpoch(spp));
    }
  }
  out.finish();
  return st;
}

}  // namespace canyon::pipeline

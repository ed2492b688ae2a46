#include "sim/scenario.h"

#include <cmath>

#include <fmt/format.h>

namespace canyon::sim {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
constexpr double kG0 = 9.80665;

// Collects the first failed check, naming the key.
struct Checker {
  std::string error;
  void operator()(bool ok, const std::string& key, const char* what) {
    if (!ok && error.empty()) error = fmt::format("key '{}' {}", key, what);
  }
};

bool finite(double v) { return std::isfinite(v); }

}  // namespace

bool applyImuGrade(ImuSpec& m, const std::string& grade) {
  if (grade == "mems") {  // Bosch BMI088 class (datasheet noise densities, calibrated offsets)
    m.gyro_noise_density = 0.014 * kDegToRad;       // 0.014 deg/s/sqrt(Hz)
    m.gyro_random_walk = 2.0e-6;                    // a few deg/h drift over minutes
    m.gyro_turn_on_bias = 0.1 * kDegToRad;          // 0.1 deg/s
    m.gyro_scale_factor_ppm = 1000.0;
    m.accel_noise_density = 160e-6 * kG0;           // 160 ug/sqrt(Hz)
    m.accel_random_walk = 4.0e-5;
    m.accel_turn_on_bias = 0.05;                    // about 5 mg
    m.accel_scale_factor_ppm = 1000.0;
  } else if (grade == "tactical") {  // fibre-optic / high-end MEMS, HG1700 / ADIS1649x class
    m.gyro_noise_density = 0.125 * kDegToRad / 60.0;  // ARW 0.125 deg/sqrt(h)
    m.gyro_random_walk = 3.0e-7;
    m.gyro_turn_on_bias = 2.0 * kDegToRad / 3600.0;   // 2 deg/h
    m.gyro_scale_factor_ppm = 150.0;
    m.accel_noise_density = 1.2e-4;                   // VRW about 0.007 m/s/sqrt(h)
    m.accel_random_walk = 3.0e-6;
    m.accel_turn_on_bias = 1.0e-3 * kG0;              // 1 mg
    m.accel_scale_factor_ppm = 300.0;
  } else {
    return false;
  }
  m.grade = grade;
  return true;
}

std::string Scenario::validate() const {
  Checker c;
  c(!name.empty(), "name", "must not be empty");
  c(start_time.year >= 1980 && start_time.year < 2100, "start_time", "must be between 1980 and 2100");
  c(finite(duration_s) && duration_s > 0.0 && duration_s <= 86400.0, "duration_s", "must be in (0, 86400]");
  c(finite(origin.lat_deg) && std::abs(origin.lat_deg) <= 85.0, "origin.lat_deg", "must be in [-85, 85]");
  c(finite(origin.lon_deg) && std::abs(origin.lon_deg) <= 180.0, "origin.lon_deg", "must be in [-180, 180]");
  c(finite(origin.h_m) && std::abs(origin.h_m) < 9000.0, "origin.h_m", "must be within +-9000 m");

  const auto& t = trajectory;
  c(t.waypoints.size() != 1, "trajectory.waypoints", "needs at least two waypoints (or none)");
  for (std::size_t i = 0; i < t.waypoints.size(); ++i) {
    const auto& w = t.waypoints[i];
    const std::string k = fmt::format("trajectory.waypoints[{}]", i);
    c(finite(w.e_m) && finite(w.n_m), k, "must have finite coordinates");
    c(finite(w.stop_s) && w.stop_s >= 0.0, k + ".stop_s", "must be >= 0");
  }
  c(finite(t.lane_offset_m) && std::abs(t.lane_offset_m) < 20.0, "trajectory.lane_offset_m", "must be within +-20 m");
  c(finite(t.cruise_speed_mps) && t.cruise_speed_mps > 0.5 && t.cruise_speed_mps <= 40.0,
    "trajectory.cruise_speed_mps", "must be in (0.5, 40]");
  c(finite(t.max_accel_mps2) && t.max_accel_mps2 > 0.05 && t.max_accel_mps2 <= 10.0, "trajectory.max_accel_mps2",
    "must be in (0.05, 10]");
  c(finite(t.max_lateral_accel_mps2) && t.max_lateral_accel_mps2 > 0.05, "trajectory.max_lateral_accel_mps2",
    "must be > 0.05");
  c(finite(t.turn_radius_m) && t.turn_radius_m >= 2.0, "trajectory.turn_radius_m", "must be >= 2");
  c(finite(t.turn_transition_m) && t.turn_transition_m > 0.1, "trajectory.turn_transition_m", "must be > 0.1");
  c(finite(t.start_still_s) && t.start_still_s >= 0.0, "trajectory.start_still_s", "must be >= 0");
  c(finite(t.stop_duration_s) && t.stop_duration_s >= 0.0, "trajectory.stop_duration_s", "must be >= 0");
  c(t.stop_every >= 0, "trajectory.stop_every", "must be >= 0");
  c(finite(t.body_height_m) && t.body_height_m > 0.1 && t.body_height_m < 10.0, "trajectory.body_height_m",
    "must be in (0.1, 10)");
  if (t.tunnel.enabled) {
    c(t.tunnel.start_s >= 0.0, "trajectory.tunnel.start_s", "must be >= 0");
    c(t.tunnel.duration_s > 0.0, "trajectory.tunnel.duration_s", "must be > 0");
    c(t.tunnel.ceiling_m > t.body_height_m + 1.0 && t.tunnel.ceiling_m < 30.0, "trajectory.tunnel.ceiling_m",
      "must be above the vehicle and below 30 m");
  }

  const auto& k = city;
  c(k.streets_ns >= 2 && k.streets_ns <= 64, "city.streets_ns", "must be in [2, 64]");
  c(k.streets_ew >= 2 && k.streets_ew <= 64, "city.streets_ew", "must be in [2, 64]");
  c(finite(k.block_m) && k.block_m >= 10.0 && k.block_m <= 1000.0, "city.block_m", "must be in [10, 1000]");
  c(finite(k.sidewalk_m) && k.sidewalk_m >= 0.0 && k.sidewalk_m <= 10.0, "city.sidewalk_m", "must be in [0, 10]");
  c(finite(k.street_width_min_m) && k.street_width_min_m >= 2.0 * k.sidewalk_m + 6.0, "city.street_width_min_m",
    "must leave at least 6 m of road between the sidewalks");
  c(finite(k.street_width_max_m) && k.street_width_max_m >= k.street_width_min_m && k.street_width_max_m <= 200.0,
    "city.street_width_max_m", "must be in [street_width_min_m, 200]");
  c(finite(k.height_min_m) && k.height_min_m > 0.0, "city.height_min_m", "must be > 0");
  c(finite(k.height_max_m) && k.height_max_m >= k.height_min_m && k.height_max_m <= 1000.0, "city.height_max_m",
    "must be in [height_min_m, 1000]");
  c(finite(k.lot_min_m) && k.lot_min_m >= 2.0, "city.lot_min_m", "must be >= 2");
  c(finite(k.lot_max_m) && k.lot_max_m >= k.lot_min_m, "city.lot_max_m", "must be >= lot_min_m");
  c(finite(k.setback_m) && k.setback_m >= 0.0 && 2.0 * k.setback_m < k.block_m - 4.0, "city.setback_m",
    "must be >= 0 and leave room in the block");
  c(k.gap_probability >= 0.0 && k.gap_probability <= 1.0, "city.gap_probability", "must be in [0, 1]");
  for (std::size_t i = 0; i < k.buildings.size(); ++i) {
    const auto& b = k.buildings[i];
    const std::string key = fmt::format("city.buildings[{}]", i);
    c(b.size_e_m > 0.0 && b.size_n_m > 0.0, key + ".size_e_m", "sizes must be > 0");
    c(b.height_m > 0.0, key + ".height_m", "must be > 0");
    c(finite(b.e_m) && finite(b.n_m) && finite(b.yaw_deg), key, "must have finite values");
  }
  for (std::size_t i = 0; i < k.streets.size(); ++i) {
    const auto& st = k.streets[i];
    const std::string key = fmt::format("city.streets[{}]", i);
    c(st.axis == "ns" || st.axis == "ew", key + ".axis", "must be ns or ew");
    const int n = st.axis == "ew" ? k.streets_ew : k.streets_ns;
    c(st.offset >= -(n / 2) && st.offset < n - n / 2, key + ".offset", "must name a street of the grid");
    c(finite(st.width_m) && st.width_m >= 2.0 * k.sidewalk_m + 6.0 && st.width_m <= 200.0, key + ".width_m",
      "must leave at least 6 m of road between the sidewalks and be <= 200");
    c(finite(st.height_min_m) && st.height_min_m > 0.0, key + ".height_min_m", "must be > 0");
    c(finite(st.height_max_m) && st.height_max_m >= st.height_min_m && st.height_max_m <= 1000.0,
      key + ".height_max_m", "must be in [height_min_m, 1000]");
  }

  const auto& f = traffic;
  c(f.vehicles_per_km >= 0.0 && f.vehicles_per_km <= 200.0, "traffic.vehicles_per_km", "must be in [0, 200]");
  c(f.pedestrians_per_km >= 0.0 && f.pedestrians_per_km <= 500.0, "traffic.pedestrians_per_km", "must be in [0, 500]");
  c(f.parked_per_km >= 0.0 && f.parked_per_km <= 200.0, "traffic.parked_per_km", "must be in [0, 200]");
  c(f.bus_fraction >= 0.0 && f.truck_fraction >= 0.0 && f.bicycle_fraction >= 0.0 &&
        f.bus_fraction + f.truck_fraction + f.bicycle_fraction <= 1.0,
    "traffic.bus_fraction", "fractions must be >= 0 and sum to at most 1");
  c(f.vehicle_speed_min_mps > 0.0 && f.vehicle_speed_max_mps >= f.vehicle_speed_min_mps,
    "traffic.vehicle_speed_max_mps", "must be >= vehicle_speed_min_mps > 0");
  c(f.pedestrian_speed_min_mps > 0.0 && f.pedestrian_speed_max_mps >= f.pedestrian_speed_min_mps,
    "traffic.pedestrian_speed_max_mps", "must be >= pedestrian_speed_min_mps > 0");

  c(finite(base_station.baseline_m) && base_station.baseline_m >= 0.0 && base_station.baseline_m <= 1e5,
    "base_station.baseline_m", "must be in [0, 100000]");
  c(finite(base_station.azimuth_deg), "base_station.azimuth_deg", "must be finite");
  c(finite(base_station.height_m) && std::abs(base_station.height_m) < 1000.0, "base_station.height_m",
    "must be within +-1000 m");

  c(imu.grade == "mems" || imu.grade == "tactical", "imu.grade", "must be mems or tactical");
  c(imu.rate_hz >= 10.0 && imu.rate_hz <= 2000.0, "imu.rate_hz", "must be in [10, 2000]");
  c(std::fmod(1e9 / imu.rate_hz, 1.0) == 0.0, "imu.rate_hz", "must give a whole number of nanoseconds per sample");
  for (auto [v, key] : {std::pair{imu.gyro_noise_density, "imu.gyro_noise_density"},
                        {imu.gyro_random_walk, "imu.gyro_random_walk"},
                        {imu.gyro_turn_on_bias, "imu.gyro_turn_on_bias"},
                        {imu.gyro_scale_factor_ppm, "imu.gyro_scale_factor_ppm"},
                        {imu.accel_noise_density, "imu.accel_noise_density"},
                        {imu.accel_random_walk, "imu.accel_random_walk"},
                        {imu.accel_turn_on_bias, "imu.accel_turn_on_bias"},
                        {imu.accel_scale_factor_ppm, "imu.accel_scale_factor_ppm"}})
    c(finite(v) && v >= 0.0, key, "must be >= 0");

  const auto& m = camera;
  c(m.rate_hz > 0.0 && m.rate_hz <= 100.0, "camera.rate_hz", "must be in (0, 100]");
  c(std::fmod(1e9 / m.rate_hz, 1.0) == 0.0, "camera.rate_hz", "must give a whole number of nanoseconds per frame");
  c(m.width >= 16 && m.width <= 4096, "camera.width", "must be in [16, 4096]");
  c(m.height >= 16 && m.height <= 4096, "camera.height", "must be in [16, 4096]");
  c(m.fx > 1.0 && m.fy > 1.0, "camera.fx", "focal lengths must be > 1 px");
  c(finite(m.cx) && finite(m.cy), "camera.cx", "must be finite");
  c(m.distortion.size() == 4 || m.distortion.size() == 5, "camera.distortion", "needs k1 k2 p1 p2 [k3]");
  for (double d : m.distortion) c(finite(d) && std::abs(d) < 2.0, "camera.distortion", "coefficients must be in (-2, 2)");
  c(m.baseline_m > 0.0 && m.baseline_m < 5.0, "camera.baseline_m", "must be in (0, 5)");
  c(m.p_b_c0.allFinite(), "camera.p_b_c0", "must be finite");
  c(std::abs(m.pitch_deg) < 60.0, "camera.pitch_deg", "must be within +-60");
  c(m.noise_dn >= 0.0 && m.noise_dn < 50.0, "camera.noise_dn", "must be in [0, 50)");
  c(m.max_range_m > 10.0, "camera.max_range_m", "must be > 10");

  const auto& g = gnss;
  c(g.rate_hz > 0.0 && g.rate_hz <= 100.0, "gnss.rate_hz", "must be in (0, 100]");
  c(std::fmod(1e9 / g.rate_hz, 1.0) == 0.0, "gnss.rate_hz", "must give a whole number of nanoseconds per epoch");
  c(g.base_rate_hz == 0.0 || (g.base_rate_hz > 0.0 && g.base_rate_hz <= 100.0 && std::fmod(1e9 / g.base_rate_hz, 1.0) == 0.0),
    "gnss.base_rate_hz", "must be 0 or in (0, 100] with a whole number of nanoseconds per epoch");
  c(!g.systems.empty(), "gnss.systems", "must not be empty");
  for (const auto& sys : g.systems)
    c(sys == "G" || sys == "R" || sys == "E" || sys == "C" || sys == "J", "gnss.systems", "entries must be G R E C or J");
  c(g.elevation_mask_deg >= -5.0 && g.elevation_mask_deg < 60.0, "gnss.elevation_mask_deg", "must be in [-5, 60)");
  c(g.antenna_lever_arm_b.allFinite(), "gnss.antenna_lever_arm_b", "must be finite");
  c(g.multipath.correlation_time_s > 0.0, "gnss.multipath.correlation_time_s", "must be > 0");
  c(g.thermal_noise.cn0_zenith_dbhz > g.thermal_noise.cn0_min_dbhz, "gnss.thermal_noise.cn0_zenith_dbhz",
    "must be above cn0_min_dbhz");
  c(g.cycle_slips.nlos_probability >= 0.0 && g.cycle_slips.nlos_probability <= 1.0,
    "gnss.cycle_slips.nlos_probability", "must be in [0, 1]");
  c(g.cycle_slips.rate_per_min >= 0.0, "gnss.cycle_slips.rate_per_min", "must be >= 0");
  c(g.nlos.max_excess_m > 0.0, "gnss.nlos.max_excess_m", "must be > 0");
  c(g.multipath.code_sigma_m >= 0.0 && g.multipath.carrier_sigma_m >= 0.0, "gnss.multipath.code_sigma_m", "sigmas must be >= 0");
  c(g.thermal_noise.code_sigma_m >= 0.0 && g.thermal_noise.carrier_sigma_m >= 0.0 && g.thermal_noise.doppler_sigma_mps >= 0.0,
    "gnss.thermal_noise.code_sigma_m", "sigmas must be >= 0");
  c(std::isfinite(g.clock.bias_s) && std::abs(g.clock.bias_s) < 1e-3, "gnss.clock.bias_s", "must be within +-1 ms");
  c(std::isfinite(g.clock.drift_sps) && std::abs(g.clock.drift_sps) < 1e-5, "gnss.clock.drift_sps", "must be within +-1e-5");
  c(g.clock.phase_noise >= 0.0 && g.clock.drift_noise >= 0.0, "gnss.clock.phase_noise", "noises must be >= 0");
  return c.error;
}

}  // namespace canyon::sim

#pragma once
// The one list of scenario keys, their units and meanings. The YAML reader, the YAML writer and
// the documentation table all walk this list, so they cannot disagree.
//
// A visitor V provides:
//   value(key, T& field, unit, doc)       for double, int, bool, uint64_t, std::string,
//                                         CalendarTime, Eigen::Vector3d, std::vector<double>,
//                                         std::vector<std::string>
//   section(key, doc, fn)                 a nested map; fn() visits its keys
//   list(key, std::vector<T>& items, doc, fn)  a sequence of maps; fn(T&) visits one item
//   justRead(key)                         true when a reader has just read `key` from the file
#include "sim/scenario.h"

namespace canyon::sim {

template <class V>
void visitScenario(V& v, Scenario& s) {
  v.value("name", s.name, "", "scenario name");
  v.value("start_time", s.start_time, "GPST", "first sample, 'YYYY-MM-DD hh:mm:ss' in GPS time");
  v.value("duration_s", s.duration_s, "s", "length of the data set");
  v.section("origin", "world-frame (ENU) origin, a street crossing", [&] {
    v.value("lat_deg", s.origin.lat_deg, "deg", "latitude");
    v.value("lon_deg", s.origin.lon_deg, "deg", "longitude");
    v.value("h_m", s.origin.h_m, "m", "ellipsoidal height of the ground");
  });
  v.section("trajectory", "the drive", [&] {
    auto& t = s.trajectory;
    v.list("waypoints", t.waypoints, "corners of the driven line; empty: automatic route",
           [&](Waypoint& w) {
             v.value("e_m", w.e_m, "m", "east");
             v.value("n_m", w.n_m, "m", "north");
             v.value("stop_s", w.stop_s, "s", "standing time here (0: drive through)");
           });
    v.value("lane_offset_m", t.lane_offset_m, "m", "automatic route: right of the centre line");
    v.value("cruise_speed_mps", t.cruise_speed_mps, "m/s", "speed on straights");
    v.value("max_accel_mps2", t.max_accel_mps2, "m/s^2", "peak along-track acceleration");
    v.value("max_lateral_accel_mps2", t.max_lateral_accel_mps2, "m/s^2", "limits the turn speed");
    v.value("turn_radius_m", t.turn_radius_m, "m", "radius of the circular part of a turn");
    v.value("turn_transition_m", t.turn_transition_m, "m", "curvature ramp at each end of a turn");
    v.value("start_still_s", t.start_still_s, "s", "standing at the start");
    v.value("stop_duration_s", t.stop_duration_s, "s", "automatic route: time per stop");
    v.value("stop_every", t.stop_every, "", "automatic route: stop before every n-th crossing");
    v.value("route_seed", t.route_seed, "", "seed of the automatic route");
    v.value("body_height_m", t.body_height_m, "m", "IMU above the ground");
    v.section("tunnel", "roofed stretch: GNSS outage", [&] {
      v.value("enabled", t.tunnel.enabled, "", "build the tunnel");
      v.value("start_s", t.tunnel.start_s, "s", "time of entering, after the start");
      v.value("duration_s", t.tunnel.duration_s, "s", "time under the roof");
      v.value("ceiling_m", t.tunnel.ceiling_m, "m", "ceiling above the ground");
    });
  });
  v.section("city", "street grid and buildings", [&] {
    auto& c = s.city;
    v.value("seed", c.seed, "", "seed of street widths and buildings");
    v.value("streets_ns", c.streets_ns, "", "count of north-south streets");
    v.value("streets_ew", c.streets_ew, "", "count of east-west streets");
    v.value("block_m", c.block_m, "m", "block size between facades of adjacent streets");
    v.value("street_width_min_m", c.street_width_min_m, "m", "facade to facade, smallest");
    v.value("street_width_max_m", c.street_width_max_m, "m", "facade to facade, largest");
    v.value("sidewalk_m", c.sidewalk_m, "m", "sidewalk width, each side");
    v.value("procedural", c.procedural, "", "fill the blocks with random buildings");
    v.value("height_min_m", c.height_min_m, "m", "procedural building height, lowest");
    v.value("height_max_m", c.height_max_m, "m", "procedural building height, highest");
    v.value("lot_min_m", c.lot_min_m, "m", "procedural building frontage, smallest");
    v.value("lot_max_m", c.lot_max_m, "m", "procedural building frontage, largest");
    v.value("setback_m", c.setback_m, "m", "facades behind the back of the sidewalk");
    v.value("gap_probability", c.gap_probability, "", "share of lots left empty");
    v.list("buildings", c.buildings, "explicit boxes, added to the procedural ones",
           [&](BuildingSpec& b) {
             v.value("e_m", b.e_m, "m", "footprint centre, east");
             v.value("n_m", b.n_m, "m", "footprint centre, north");
             v.value("size_e_m", b.size_e_m, "m", "footprint size along east before yaw");
             v.value("size_n_m", b.size_n_m, "m", "footprint size along north before yaw");
             v.value("height_m", b.height_m, "m", "height");
             v.value("yaw_deg", b.yaw_deg, "deg", "rotation, counter-clockwise from east");
           });
    v.list("streets", c.streets, "streets with their own width and frontage heights (street canyons)",
           [&](StreetSpec& t) {
             v.value("axis", t.axis, "", "ns (runs north-south) or ew");
             v.value("offset", t.offset, "", "streets from the one through the origin, east / north positive");
             v.value("width_m", t.width_m, "m", "facade to facade");
             v.value("height_min_m", t.height_min_m, "m", "fronting buildings, lowest");
             v.value("height_max_m", t.height_max_m, "m", "fronting buildings, highest");
           });
  });
  v.section("traffic", "other road users", [&] {
    auto& t = s.traffic;
    v.value("seed", t.seed, "", "seed of the traffic");
    v.value("vehicles_per_km", t.vehicles_per_km, "1/km", "moving vehicles per lane-km");
    v.value("pedestrians_per_km", t.pedestrians_per_km, "1/km", "people per sidewalk-km");
    v.value("parked_per_km", t.parked_per_km, "1/km", "parked cars per kerb-km");
    v.value("bus_fraction", t.bus_fraction, "", "share of buses among moving vehicles");
    v.value("truck_fraction", t.truck_fraction, "", "share of trucks among moving vehicles");
    v.value("bicycle_fraction", t.bicycle_fraction, "", "share of bicycles among moving vehicles");
    v.value("vehicle_speed_min_mps", t.vehicle_speed_min_mps, "m/s", "vehicle speed, lowest");
    v.value("vehicle_speed_max_mps", t.vehicle_speed_max_mps, "m/s", "vehicle speed, highest");
    v.value("pedestrian_speed_min_mps", t.pedestrian_speed_min_mps, "m/s", "walking speed, lowest");
    v.value("pedestrian_speed_max_mps", t.pedestrian_speed_max_mps, "m/s", "walking speed, highest");
    v.value("cutout_dir", t.cutout_dir, "", "folder of PNG cutouts <class>*.png pasted on objects");
  });
  v.section("base_station", "reference receiver in the open", [&] {
    v.value("baseline_m", s.base_station.baseline_m, "m", "horizontal distance from the origin");
    v.value("azimuth_deg", s.base_station.azimuth_deg, "deg", "direction, clockwise from north");
    v.value("height_m", s.base_station.height_m, "m", "antenna above the origin height");
  });
  v.section("imu", "IMU grade and errors; grade sets the magnitudes, keys beside it override", [&] {
    auto& m = s.imu;
    v.value("grade", m.grade, "", "mems (BMI088 class) or tactical");
    if (v.justRead("grade")) applyImuGrade(m, m.grade);  // validate() reports an unknown grade
    v.value("rate_hz", m.rate_hz, "Hz", "sample rate");
    v.value("errors", m.errors, "", "false: ideal measurements");
    v.value("gyro_noise_density", m.gyro_noise_density, "rad/s/sqrt(Hz)", "white noise");
    v.value("gyro_random_walk", m.gyro_random_walk, "rad/s^2/sqrt(Hz)", "bias random walk");
    v.value("gyro_turn_on_bias", m.gyro_turn_on_bias, "rad/s", "constant bias, 1 sigma per axis");
    v.value("gyro_scale_factor_ppm", m.gyro_scale_factor_ppm, "ppm", "1 sigma per axis");
    v.value("accel_noise_density", m.accel_noise_density, "m/s^2/sqrt(Hz)", "white noise");
    v.value("accel_random_walk", m.accel_random_walk, "m/s^3/sqrt(Hz)", "bias random walk");
    v.value("accel_turn_on_bias", m.accel_turn_on_bias, "m/s^2", "constant bias, 1 sigma per axis");
    v.value("accel_scale_factor_ppm", m.accel_scale_factor_ppm, "ppm", "1 sigma per axis");
  });
  v.section("camera", "stereo pair (cam0 left, cam1 right), pinhole radtan", [&] {
    auto& c = s.camera;
    v.value("rate_hz", c.rate_hz, "Hz", "frame rate");
    v.value("width", c.width, "px", "image width");
    v.value("height", c.height, "px", "image height");
    v.value("fx", c.fx, "px", "focal length x");
    v.value("fy", c.fy, "px", "focal length y");
    v.value("cx", c.cx, "px", "principal point x");
    v.value("cy", c.cy, "px", "principal point y");
    v.value("distortion", c.distortion, "", "radtan k1 k2 p1 p2");
    v.value("baseline_m", c.baseline_m, "m", "cam0 to cam1 distance");
    v.value("p_b_c0", c.p_b_c0, "m", "cam0 optical centre in the body frame");
    v.value("pitch_deg", c.pitch_deg, "deg", "downward tilt of the optical axes");
    v.value("noise_dn", c.noise_dn, "grey levels", "image noise sigma");
    v.value("color", c.color, "", "BGR instead of grey images");
    v.value("labels", c.labels, "", "write labels/");
    v.value("max_range_m", c.max_range_m, "m", "far clipping distance");
  });
  v.section("gnss", "GNSS receivers and error sources", [&] {
    auto& g = s.gnss;
    v.value("rate_hz", g.rate_hz, "Hz", "rover epoch rate");
    v.value("base_rate_hz", g.base_rate_hz, "Hz", "reference-station epoch rate; 0: rate_hz");
    v.value("nav_file", g.nav_file, "", "RINEX navigation file with the orbits; empty: nominal constellations");
    v.value("systems", g.systems, "", "constellations (G R E C J)");
    v.value("elevation_mask_deg", g.elevation_mask_deg, "deg", "not tracked below");
    v.value("antenna_lever_arm_b", g.antenna_lever_arm_b, "m", "antenna in the body frame");
    v.section("clock", "receiver clocks", [&] {
      v.value("enabled", g.clock.enabled, "", "simulate the clock errors");
      v.value("bias_s", g.clock.bias_s, "s", "offset at the start");
      v.value("drift_sps", g.clock.drift_sps, "s/s", "drift at the start");
      v.value("phase_noise", g.clock.phase_noise, "s/sqrt(s)", "random walk of the offset");
      v.value("drift_noise", g.clock.drift_noise, "s/s/sqrt(s)", "random walk of the drift");
    });
    v.section("ionosphere", "ionospheric delay", [&] {
      v.value("enabled", g.ionosphere.enabled, "", "delay the signals");
      v.value("scale", g.ionosphere.scale, "", "multiplier on the Klobuchar delay");
      v.value("gradient_mm_per_km", g.ionosphere.gradient_mm_per_km, "mm/km", "rover-base zenith difference");
    });
    v.section("troposphere", "tropospheric delay", [&] {
      v.value("enabled", g.troposphere.enabled, "", "delay the signals");
      v.value("zenith_wet_error_m", g.troposphere.zenith_wet_error_m, "m", "true minus modelled wet delay");
      v.value("gradient_mm_per_km", g.troposphere.gradient_mm_per_km, "mm/km", "rover-base zenith difference");
    });
    v.section("multipath", "line-of-sight multipath", [&] {
      v.value("enabled", g.multipath.enabled, "", "add multipath");
      v.value("code_sigma_m", g.multipath.code_sigma_m, "m", "code, at 15 deg elevation");
      v.value("carrier_sigma_m", g.multipath.carrier_sigma_m, "m", "carrier");
      v.value("correlation_time_s", g.multipath.correlation_time_s, "s", "Gauss-Markov time constant");
    });
    v.section("nlos", "reflected-only and blocked signals", [&] {
      v.value("enabled", g.nlos.enabled, "", "track reflected-only signals");
      v.value("attenuation_db", g.nlos.attenuation_db, "dB", "C/N0 loss by reflection");
      v.value("attenuation_spread_db", g.nlos.attenuation_spread_db, "dB", "1-sigma spread of the reflection loss");
      v.value("max_excess_m", g.nlos.max_excess_m, "m", "longest extra path kept");
      v.value("diffraction_db", g.nlos.diffraction_db, "dB", "C/N0 loss of a blocked signal");
    });
    v.section("thermal_noise", "receiver noise", [&] {
      v.value("enabled", g.thermal_noise.enabled, "", "add noise");
      v.value("code_sigma_m", g.thermal_noise.code_sigma_m, "m", "code at cn0_zenith_dbhz");
      v.value("carrier_sigma_m", g.thermal_noise.carrier_sigma_m, "m", "carrier at cn0_zenith_dbhz");
      v.value("doppler_sigma_mps", g.thermal_noise.doppler_sigma_mps, "m/s", "range rate at cn0_zenith_dbhz");
      v.value("cn0_zenith_dbhz", g.thermal_noise.cn0_zenith_dbhz, "dB-Hz", "C/N0 at zenith");
      v.value("cn0_min_dbhz", g.thermal_noise.cn0_min_dbhz, "dB-Hz", "tracking threshold");
      v.value("fading_db", g.thermal_noise.fading_db, "dB", "1-sigma slow C/N0 fading");
    });
    v.section("cycle_slips", "carrier-phase cycle slips", [&] {
      v.value("enabled", g.cycle_slips.enabled, "", "insert cycle slips");
      v.value("rate_per_min", g.cycle_slips.rate_per_min, "1/min", "random slips per satellite");
      v.value("nlos_probability", g.cycle_slips.nlos_probability, "", "slip chance at a LOS/NLOS change");
    });
  });
}

}  // namespace canyon::sim

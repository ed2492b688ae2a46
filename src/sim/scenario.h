#pragma once
// A simulation scenario: where and when, the city, the drive, the traffic, the sensors and the
// GNSS error sources. Every field has an in-class default (the built-in `urban-canyon`
// scenario) and a unit; scenario_yaml.h reads and writes it as YAML, with the key list in
// scenario_fields.h (one list for reader, writer and docs).
//
// Frames: the world frame w is the local East-North-Up frame at the scenario origin, fixed to
// the Earth (a tangent plane; it does not follow the Earth's curvature). The ground is the
// plane z_w = 0. The body frame b is the IMU frame: x forward, y left, z up.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/time.h"

namespace canyon::sim {

struct OriginSpec {
  double lat_deg = 22.2988;   ///< deg, latitude of the world-frame origin (a street crossing)
  double lon_deg = 114.1722;  ///< deg, longitude
  double h_m = 5.0;           ///< m, ellipsoidal height of the ground at the origin
};

/// A corner of the driven polyline (already on the lane, not the street centre line).
struct Waypoint {
  double e_m = 0.0, n_m = 0.0;  ///< m, world frame
  double stop_s = 0.0;          ///< s, standing time at this waypoint (0: drive through)
};

/// A roofed stretch of the drive: GNSS blocked from above while the vehicle is inside.
struct TunnelSpec {
  bool enabled = false;
  double start_s = 60.0;     ///< s after the start: the vehicle enters the tunnel
  double duration_s = 10.0;  ///< s: the vehicle is under the roof this long
  double ceiling_m = 5.5;    ///< m above ground
};

struct TrajectorySpec {
  std::vector<Waypoint> waypoints;     ///< empty: an automatic route on the street grid
  double lane_offset_m = 1.75;         ///< m right of the street centre line (auto route)
  double cruise_speed_mps = 10.0;      ///< m/s on straights
  double max_accel_mps2 = 1.2;         ///< m/s^2, peak along-track acceleration
  double max_lateral_accel_mps2 = 2.0; ///< m/s^2, limits the speed in turns
  double turn_radius_m = 9.0;          ///< m, radius of the circular part of a turn
  double turn_transition_m = 6.0;      ///< m, curvature ramp at each end of a turn
  double start_still_s = 10.0;         ///< s standing at the start (initialisation)
  double stop_duration_s = 8.0;        ///< s per stop of the automatic route
  int stop_every = 3;                  ///< auto route: stop before every n-th crossing (0: never)
  uint64_t route_seed = 11;            ///< seed of the automatic route
  double body_height_m = 1.4;          ///< m, IMU (body origin) above the ground
  TunnelSpec tunnel;
};

/// An explicitly listed building: a box standing on the ground.
struct BuildingSpec {
  double e_m = 0.0, n_m = 0.0;            ///< m, centre of the footprint
  double size_e_m = 20.0, size_n_m = 20.0; ///< m, footprint before rotation
  double height_m = 30.0;                 ///< m
  double yaw_deg = 0.0;                   ///< deg, rotation about up (counter-clockwise from east)
};

/// One street of the grid with its own width and its own heights for the buildings that line
/// it (both sides, its whole length): a narrow street between towers, a real street canyon.
struct StreetSpec {
  std::string axis = "ns";     ///< ns (the street runs north-south) | ew (east-west)
  int offset = 0;              ///< streets from the one through the origin (0), east / north positive
  /// m, facade to facade (sidewalks included). 17.5 m = two 3 m sidewalks, a lane each way and a
  /// parking lane (traffic needs 2.2 m beside the lanes): at 13 m the canyon held no parked cars,
  /// which the vision evaluation needs (parked features must be kept).
  double width_m = 17.5;
  double height_min_m = 60.0;  ///< m, buildings fronting the street, lowest
  double height_max_m = 120.0; ///< m, highest
};

/// A Manhattan grid of streets with buildings on the blocks between them. The origin is the
/// crossing in the middle of the grid.
struct CitySpec {
  uint64_t seed = 7;                   ///< seed of street widths and procedural buildings
  int streets_ns = 7;                  ///< count of streets running north-south
  int streets_ew = 7;                  ///< count of streets running east-west
  double block_m = 80.0;               ///< m, block size between the kerbs of adjacent streets
  double street_width_min_m = 15.0;    ///< m, kerb-to-kerb plus sidewalks, facade to facade
  double street_width_max_m = 25.0;    ///< m
  double sidewalk_m = 3.0;             ///< m, each side
  bool procedural = true;              ///< fill the blocks with random buildings
  double height_min_m = 30.0;          ///< m, procedural building heights
  double height_max_m = 100.0;         ///< m
  double lot_min_m = 14.0;             ///< m, frontage of a procedural building
  double lot_max_m = 34.0;             ///< m
  double setback_m = 0.0;              ///< m, facades behind the back of the sidewalk
  double gap_probability = 0.08;       ///< share of lots left empty (plazas, alleys)
  std::vector<BuildingSpec> buildings; ///< added to the procedural ones
  /// Streets with their own width and frontage heights. Default: the north-south street through
  /// the origin is 13 m wide between 60-120 m towers (H/W about 7, as the side streets of Tsim
  /// Sha Tsui and Mong Kok), the rest of the grid 15-25 m between 30-100 m buildings.
  std::vector<StreetSpec> streets = {StreetSpec{}};
};

/// Other road users. Densities are per km of lane, sidewalk or kerb over the whole grid;
/// objects that would run into the ego vehicle are shifted or dropped.
struct TrafficSpec {
  uint64_t seed = 5;
  double vehicles_per_km = 14.0;       ///< moving vehicles per lane-km
  double pedestrians_per_km = 25.0;    ///< walking people per sidewalk-km
  double parked_per_km = 40.0;         ///< parked cars per kerb-km (where the road has room)
  double bus_fraction = 0.08;          ///< of moving vehicles
  double truck_fraction = 0.10;        ///< of moving vehicles
  double bicycle_fraction = 0.06;      ///< of moving vehicles
  double vehicle_speed_min_mps = 4.0;  ///< m/s
  double vehicle_speed_max_mps = 11.0; ///< m/s
  double pedestrian_speed_min_mps = 0.8;  ///< m/s
  double pedestrian_speed_max_mps = 1.6;  ///< m/s
  std::string cutout_dir;              ///< optional folder of PNG cutouts (with alpha) per class
};

/// The reference station: on a roof in the open, at a baseline from the origin.
struct BaseStationSpec {
  double baseline_m = 1000.0;  ///< m, horizontal distance from the origin
  double azimuth_deg = 45.0;   ///< deg, direction from the origin, clockwise from north
  double height_m = 20.0;      ///< m, antenna height above the origin's ellipsoidal height
};

/// IMU grade and error magnitudes; `grade` sets all magnitudes (applyImuGrade; the defaults
/// here are those of "mems"), and keys given beside it override single values.
struct ImuSpec {
  static constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
  std::string grade = "mems";           ///< mems (BMI088 class) | tactical
  double rate_hz = 200.0;               ///< Hz
  bool errors = true;                   ///< false: ideal measurements
  double gyro_noise_density = 0.014 * kDegToRad;  ///< rad/s/sqrt(Hz) (0.014 deg/s/sqrt(Hz))
  double gyro_random_walk = 2.0e-6;     ///< rad/s^2/sqrt(Hz), bias random walk
  double gyro_turn_on_bias = 0.1 * kDegToRad;     ///< rad/s, 1 sigma per axis (0.1 deg/s)
  double gyro_scale_factor_ppm = 1000;  ///< ppm, 1 sigma per axis
  double accel_noise_density = 160e-6 * 9.80665;  ///< m/s^2/sqrt(Hz) (160 ug/sqrt(Hz))
  double accel_random_walk = 4.0e-5;    ///< m/s^3/sqrt(Hz), bias random walk
  double accel_turn_on_bias = 0.05;     ///< m/s^2, 1 sigma per axis (about 5 mg)
  double accel_scale_factor_ppm = 1000; ///< ppm, 1 sigma per axis
};

/// The stereo camera pair: identical pinhole radtan cameras, parallel, looking forward.
struct CameraSpec {
  double rate_hz = 10.0;   ///< Hz
  int width = 752;         ///< px
  int height = 480;        ///< px
  double fx = 458.654, fy = 457.296;  ///< px
  double cx = 367.215, cy = 248.375;  ///< px
  std::vector<double> distortion = {-0.20, 0.04, 2.0e-4, -1.0e-4};  ///< radtan k1 k2 p1 p2
  double baseline_m = 0.11;           ///< m, left (cam0) to right (cam1)
  Eigen::Vector3d p_b_c0 = {0.6, 0.055, 0.35};  ///< m, cam0 optical centre in the body frame
  double pitch_deg = 4.0;             ///< deg, downward tilt of the optical axes
  double noise_dn = 1.5;              ///< grey levels, sigma of the image noise
  bool color = false;                 ///< BGR images instead of grey
  bool labels = true;                 ///< write labels/ (masks and boxes)
  double max_range_m = 400.0;         ///< m, far clipping distance
};

/// On/off and magnitude of one GNSS error source (read by the GNSS synthesis).
struct GnssClockSpec {
  bool enabled = true;
  double bias_s = 1.0e-4;             ///< s, receiver clock offset at the start
  double drift_sps = 5.0e-8;          ///< s/s, receiver clock drift at the start
  double phase_noise = 1.0e-10;       ///< s/sqrt(s), random walk of the offset
  double drift_noise = 1.0e-10;       ///< s/s/sqrt(s), random walk of the drift
};
struct GnssIonoSpec {
  bool enabled = true;
  /// True delay = scale x Klobuchar: the broadcast model removes only 1/scale of it (Klobuchar
  /// typically corrects 50-70 % of the real delay), so receivers see a realistic residual.
  double scale = 1.5;                 ///< multiplier on the Klobuchar delay
  double gradient_mm_per_km = 2.0;    ///< mm/km, zenith delay difference rover-base
};
struct GnssTropoSpec {
  bool enabled = true;
  double zenith_wet_error_m = 0.03;   ///< m, true minus modelled zenith wet delay
  double gradient_mm_per_km = 1.0;    ///< mm/km, zenith delay difference rover-base
};
struct GnssMultipathSpec {
  bool enabled = true;
  double code_sigma_m = 0.6;          ///< m, line-of-sight code multipath at 15 deg elevation
  double carrier_sigma_m = 0.004;     ///< m, carrier multipath
  double correlation_time_s = 5.0;    ///< s, Gauss-Markov time constant
};
struct GnssNlosSpec {
  bool enabled = true;
  double attenuation_db = 10.0;       ///< dB, C/N0 loss of a reflected-only signal, mean
  /// dB, 1-sigma spread of that loss (Gauss-Markov per satellite, multipath correlation time):
  /// facade materials and reflection angles differ, so NLOS and low LOS C/N0 overlap as on real
  /// receivers instead of being separable by one threshold.
  double attenuation_spread_db = 4.0;
  double max_excess_m = 150.0;        ///< m, reflections with longer extra path are dropped
  /// dB, C/N0 loss of a blocked signal with no reflection (diffraction over the roof edge); it is
  /// tracked only if the C/N0 stays above the threshold, which with the defaults never happens.
  double diffraction_db = 25.0;
};
struct GnssThermalSpec {
  bool enabled = true;
  double code_sigma_m = 0.25;         ///< m, code noise at cn0_zenith_dbhz
  double carrier_sigma_m = 0.0015;    ///< m, carrier noise at cn0_zenith_dbhz
  double doppler_sigma_mps = 0.03;    ///< m/s, range-rate noise at cn0_zenith_dbhz
  double cn0_zenith_dbhz = 48.0;      ///< dB-Hz at zenith, line of sight
  double cn0_min_dbhz = 28.0;         ///< dB-Hz, tracking threshold
  double fading_db = 2.5;             ///< dB, 1-sigma slow C/N0 fading of every signal (Gauss-Markov)
};
struct GnssSlipSpec {
  bool enabled = true;
  double rate_per_min = 0.1;          ///< random slips per satellite per minute
  double nlos_probability = 0.3;      ///< chance of a slip at a LOS/NLOS transition
};

struct GnssSpec {
  double rate_hz = 10.0;                                       ///< Hz, rover epoch rate
  double base_rate_hz = 0.0;                                   ///< Hz, reference epochs; 0: rate_hz
  /// RINEX navigation file with the orbits (relative paths from the working directory); empty:
  /// nominal GPS, GLONASS, Galileo, BeiDou and QZSS constellations (gnss_constellation.h).
  std::string nav_file;
  /// Constellations the receivers track. Default: a three-system receiver (GPS, Galileo,
  /// BeiDou). With all five systems the urban canyon still tracks >= 7 satellites at every
  /// epoch and its GDOP never exceeds 9; with three, satellite counts drop below 5 and GDOP
  /// peaks above 25 as in real street canyons (the Hong Kong u-blox data track GPS+BeiDou).
  /// The nav file holds all five either way.
  std::vector<std::string> systems = {"G", "E", "C"};
  double elevation_mask_deg = 5.0;                             ///< deg, not tracked below
  Eigen::Vector3d antenna_lever_arm_b = {0.0, 0.0, 0.45};     ///< m, antenna in the body frame
  GnssClockSpec clock;
  GnssIonoSpec ionosphere;
  GnssTropoSpec troposphere;
  GnssMultipathSpec multipath;
  GnssNlosSpec nlos;
  GnssThermalSpec thermal_noise;
  GnssSlipSpec cycle_slips;
};

struct Scenario {
  std::string name = "urban-canyon";
  CalendarTime start_time{2024, 6, 24, 8, 20, 0.0};  ///< GPST
  double duration_s = 300.0;                          ///< s
  OriginSpec origin;
  TrajectorySpec trajectory;
  CitySpec city;
  TrafficSpec traffic;
  BaseStationSpec base_station;
  ImuSpec imu;
  CameraSpec camera;
  GnssSpec gnss;

  GpsTime startTime() const { return GpsTime::fromCalendar(start_time); }
  /// First problem found, naming the key ("" when valid).
  std::string validate() const;
};

/// Built-in scenarios: open-sky, urban-canyon (the default), tunnel, dense-traffic.
std::vector<std::string> builtinScenarioNames();
/// Throws UsageError for an unknown name.
Scenario scenarioByName(const std::string& name);

/// Sets the IMU magnitudes of a grade ("mems" or "tactical"); false for an unknown grade.
bool applyImuGrade(ImuSpec& imu, const std::string& grade);

}  // namespace canyon::sim

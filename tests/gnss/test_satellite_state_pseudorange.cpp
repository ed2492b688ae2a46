// End-to-end check of satellite positions and clocks against real pseudoranges: at the first
// epoch of the Septentrio base (2024-06-24 08:20:00 GPST, surveyed position), the dual-frequency
// ionosphere-free pseudorange minus the geometric range (Sagnac included), plus the satellite
// clock, minus a simple troposphere must be one receiver clock bias per system plus noise of a
// few metres. Errors in time scales, clock signs, relativity, GEO rotation or the GLONASS
// integration show up as tens of metres to kilometres.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "common/data_paths.h"
#include "common/geodesy.h"
#include "gnss/rinex_nav.h"
#include "gnss/satellite_state.h"

namespace canyon::gnss {
namespace {

constexpr const char* kDir = "gnss/matrtklib_static_septentrio_2024";

struct SatCodes {
  SatId sat;
  std::map<std::string, double> code_m;  ///< "C1C" -> metres
};

/// Pseudoranges of the first epoch of a RINEX 3 observation file (a minimal reader, so that this
/// test does not depend on the observation reader).
std::vector<SatCodes> firstEpoch(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  std::map<char, std::vector<std::string>> types;
  char cur = 0;
  while (std::getline(in, line)) {
    if (line.find("END OF HEADER") != std::string::npos) break;
    if (line.size() < 60 || line.find("SYS / # / OBS TYPES") == std::string::npos) continue;
    if (line[0] != ' ') cur = line[0];
    for (std::size_t c = 7; c + 3 <= 58; c += 4)
      if (line[c] != ' ') types[cur].push_back(line.substr(c, 3));
  }
  std::vector<SatCodes> out;
  while (std::getline(in, line) && line.rfind(">", 0) != 0) {}
  const int n = std::stoi(line.substr(32, 3));
  for (int i = 0; i < n && std::getline(in, line); ++i) {
    SatCodes s;
    const auto id = SatId::parse(line.substr(0, 3));
    if (!id) continue;
    s.sat = *id;
    const auto& t = types[line[0]];
    for (std::size_t k = 0; k < t.size(); ++k) {
      const std::size_t col = 3 + 16 * k;
      if (t[k][0] != 'C' || col + 14 > line.size()) continue;
      const std::string f = line.substr(col, 14);
      if (f.find_first_not_of(' ') != std::string::npos) s.code_m[t[k]] = std::stod(f);
    }
    out.push_back(s);
  }
  return out;
}

struct Pair {
  const char* c1;
  const char* c2;
  char band1, band2;
};

Pair pairFor(System s) {
  switch (s) {
    case System::GPS: return {"C1C", "C2W", '1', '2'};
    case System::GAL: return {"C1C", "C5Q", '1', '5'};
    case System::BDS: return {"C2I", "C6I", '2', '6'};
    case System::QZS: return {"C1C", "C2L", '1', '2'};
    default: return {"C1C", "C2C", '1', '2'};
  }
}

TEST(SatelliteStatePseudorange, IonosphereFreeResidualsAreSmall) {
  const auto root = dataRoot(CANYON_SOURCE_DIR);
  if (!root || !std::filesystem::exists(*root / kDir / "base.obs")) GTEST_SKIP() << "skipped: data not found";
  Diagnostics diag;
  const NavData nav = readRinexNav((*root / kDir / "base.nav").string(), diag);
  std::ifstream pos_in(*root / kDir / "base_position.txt");
  Geodetic g;
  pos_in >> g.lat >> g.lon >> g.h;
  g.lat *= kDeg;
  g.lon *= kDeg;
  const Eigen::Vector3d rx = geodeticToEcef(g);
  const GpsTime t_rx = GpsTime::fromCalendar({2024, 6, 24, 8, 20, 0.0});

  const std::vector<SatCodes> epoch = firstEpoch(*root / kDir / "base.obs");
  // Residuals for a receiver clock bias guess (m): the true reception time is t_rx - bias / c.
  auto residuals = [&](double rx_bias_m) {
    std::map<System, std::vector<std::pair<SatId, double>>> res;
    const GpsTime t_true = t_rx - rx_bias_m / kSpeedOfLight;
    for (const SatCodes& s : epoch) {
      const Pair p = pairFor(s.sat.sys);
      if (!s.code_m.count(p.c1) || !s.code_m.count(p.c2)) continue;
      int k = 0;
      if (s.sat.sys == System::GLO) {
        const auto ch = glonassChannel(nav, s.sat.prn);
        if (!ch) continue;
        k = *ch;
      }
      // Galileo E1/E5a: the F/NAV clock is the one referred to this pair.
      const GalileoNav kind = GalileoNav::PreferFnav;
      double p1 = s.code_m.at(p.c1);
      const double p2 = s.code_m.at(p.c2);
      const double tau = (p1 - rx_bias_m) / kSpeedOfLight;
      auto st = satelliteState(nav, s.sat, t_true - tau, false, kind);
      if (!st) continue;
      st = satelliteState(nav, s.sat, t_true - tau - st->clock_s, false, kind);
      // BeiDou clocks refer to B3I: B1I carries TGD1 (BDS-SIS-ICD 5.2.4.10).
      if (s.sat.sys == System::BDS) p1 -= kSpeedOfLight * st->tgd[0];
      const double f1 = carrierFrequency(s.sat.sys, p.band1, k), f2 = carrierFrequency(s.sat.sys, p.band2, k);
      const double p_if = (f1 * f1 * p1 - f2 * f2 * p2) / (f1 * f1 - f2 * f2);
      // Earth rotation during the signal's flight (Sagnac).
      const double th = kOmegaEarth * tau;
      const Eigen::Vector3d sat(std::cos(th) * st->pos.x() + std::sin(th) * st->pos.y(),
                                -std::sin(th) * st->pos.x() + std::cos(th) * st->pos.y(), st->pos.z());
      const double el = azimuthElevation(rx, sat).el;
      if (el < 15.0 * kDeg) continue;
      const double tropo = 2.4 / std::sin(el);
      res[s.sat.sys].push_back({s.sat, p_if - (sat - rx).norm() + kSpeedOfLight * st->clock_s - tropo});
    }
    return res;
  };
  auto median = [](const std::vector<std::pair<SatId, double>>& v) {
    std::vector<double> r;
    for (const auto& x : v) r.push_back(x.second);
    if (r.empty()) return 0.0;
    std::nth_element(r.begin(), r.begin() + static_cast<long>(r.size() / 2), r.end());
    return r[r.size() / 2];
  };
  // The receiver clock is off by ~245 us; one pass with the GPS estimate fixes the timing.
  auto res = residuals(0.0);
  const double gps_bias = median(res[System::GPS]);
  res = residuals(gps_bias);

  // Spread about the per-system receiver clock bias (median), with the tolerance per system.
  // Measured: GPS/GAL/QZS within 5 m, BDS within 7 m, GLONASS within 10 m (inter-frequency
  // biases); all system biases within 15 m of GPS.
  const std::map<System, std::pair<int, double>> want{{System::GPS, {8, 5.0}}, {System::GAL, {6, 5.0}},
                                                      {System::BDS, {15, 8.0}}, {System::QZS, {2, 5.0}},
                                                      {System::GLO, {6, 12.0}}};
  for (const auto& [sys, w] : want) {
    auto& v = res[sys];
    SCOPED_TRACE(std::string(1, systemChar(sys)));
    ASSERT_GE(static_cast<int>(v.size()), w.first);
    const double bias = median(v);
    // One receiver clock: the system biases differ by inter-system biases of a few ns only.
    EXPECT_NEAR(bias, gps_bias, 30.0);
    for (const auto& [sat, x] : v) {
      EXPECT_LT(std::fabs(x - bias), w.second) << sat.toString();
      RecordProperty(sat.toString(), std::to_string(x - bias));
    }
    RecordProperty(std::string("bias_") + systemChar(sys), std::to_string(bias));
  }
}

}  // namespace
}  // namespace canyon::gnss

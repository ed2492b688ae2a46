// read -> write (RINEX 3.04) -> read keeps every field to the printed precision (13 significant
// digits of a D19.12 field; times to the nanosecond, the transmission time to 1 us).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <sstream>

#include "common/data_paths.h"
#include "gnss/rinex_nav.h"

namespace canyon::gnss {
namespace {

// Half a unit in the 13th significant digit, plus room for the km <-> m scaling of GLONASS.
void expectSame(double a, double b, const char* what) {
  EXPECT_LE(std::fabs(a - b), 6e-13 * std::fabs(a) + 1e-300) << what << ": " << a << " vs " << b;
}

#define SAME(field) expectSame(a.field, b.field, #field)

void expectSameKepler(const KeplerEphemeris& a, const KeplerEphemeris& b) {
  SCOPED_TRACE(a.sat.toString() + " " + a.toe.toString());
  EXPECT_EQ(a.sat, b.sat);
  EXPECT_EQ(a.toc, b.toc);
  EXPECT_EQ(a.toe, b.toe);
  EXPECT_NEAR(a.ttr - b.ttr, 0.0, 1e-6);
  EXPECT_EQ(a.week, b.week);
  SAME(toe_s);
  SAME(af0);
  SAME(af1);
  SAME(af2);
  SAME(sqrt_a);
  SAME(e);
  SAME(i0);
  SAME(omega0);
  SAME(omega);
  SAME(m0);
  SAME(delta_n);
  SAME(idot);
  SAME(omega_dot);
  SAME(cuc);
  SAME(cus);
  SAME(crc);
  SAME(crs);
  SAME(cic);
  SAME(cis);
  SAME(tgd[0]);
  SAME(tgd[1]);
  SAME(accuracy_m);
  SAME(fit_interval_h);
  EXPECT_EQ(a.iode, b.iode);
  EXPECT_EQ(a.iodc, b.iodc);
  EXPECT_EQ(a.health, b.health);
  EXPECT_EQ(a.code, b.code);
  EXPECT_EQ(a.l2p_flag, b.l2p_flag);
}

void expectSameGlonass(const GlonassEphemeris& a, const GlonassEphemeris& b) {
  SCOPED_TRACE(a.sat.toString() + " " + a.toe.toString());
  EXPECT_EQ(a.sat, b.sat);
  EXPECT_EQ(a.toe, b.toe);
  EXPECT_NEAR(a.tof - b.tof, 0.0, 1e-6);
  EXPECT_EQ(a.freq_channel, b.freq_channel);
  EXPECT_EQ(a.health, b.health);
  EXPECT_EQ(a.age_days, b.age_days);
  for (int i = 0; i < 3; ++i) {
    expectSame(a.pos[i], b.pos[i], "pos");
    expectSame(a.vel[i], b.vel[i], "vel");
    expectSame(a.acc[i], b.acc[i], "acc");
  }
  SAME(tau_n);
  SAME(gamma_n);
}

#undef SAME

void expectSameNav(const NavData& a, const NavData& b) {
  EXPECT_EQ(a.gps_iono.valid, b.gps_iono.valid);
  EXPECT_EQ(a.bds_iono.valid, b.bds_iono.valid);
  for (int i = 0; i < 4; ++i) {
    if (a.gps_iono.valid) {
      EXPECT_DOUBLE_EQ(a.gps_iono.alpha[i], b.gps_iono.alpha[i]);
      EXPECT_DOUBLE_EQ(a.gps_iono.beta[i], b.gps_iono.beta[i]);
    }
    if (a.bds_iono.valid) {
      EXPECT_DOUBLE_EQ(a.bds_iono.alpha[i], b.bds_iono.alpha[i]);
      EXPECT_DOUBLE_EQ(a.bds_iono.beta[i], b.bds_iono.beta[i]);
    }
  }
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(a.gal_iono[i], b.gal_iono[i]);
  EXPECT_EQ(a.leap_seconds, b.leap_seconds);
  ASSERT_EQ(a.kepler.size(), b.kepler.size());
  ASSERT_EQ(a.glonass.size(), b.glonass.size());
  for (std::size_t i = 0; i < a.kepler.size(); ++i) expectSameKepler(a.kepler[i], b.kepler[i]);
  for (std::size_t i = 0; i < a.glonass.size(); ++i) expectSameGlonass(a.glonass[i], b.glonass[i]);
}

NavData writeAndRead(const NavData& nav) {
  std::stringstream ss;
  writeRinexNav(ss, nav);
  Diagnostics diag;
  NavData back = readRinexNav(ss, "written.nav", diag);
  for (const auto& w : diag.warnings()) ADD_FAILURE() << w.toString();
  return back;
}

// Synthetic records with random values in broadcast ranges; every system the writer writes.
NavData randomNav(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> iod(0, 1023);
  NavData nav;
  nav.gps_iono = {{1.1e-8, 1.5e-8, -6e-8, -6e-8}, {8.8e4, 1.6e4, -2.0e5, -1.3e5}, true};
  nav.bds_iono = {{9.3e-9, 8.9e-8, -1.0e-6, 2.1e-6}, {1.2e5, -6.9e5, 6.9e6, -7.4e6}, true};
  nav.gal_iono = {161.75, 0.66016, 0.019379};
  nav.leap_seconds = 18;
  const GpsTime t0 = GpsTime::fromCalendar({2024, 6, 29, 23, 0, 0.0});  // Saturday: week ends soon
  const SatId sats[] = {{System::GPS, 5}, {System::GAL, 27}, {System::BDS, 3}, {System::BDS, 30}, {System::QZS, 2}};
  for (int k = 0; k < 20; ++k) {
    for (SatId s : sats) {
      KeplerEphemeris e;
      e.sat = s;
      e.toe = t0 + 1800.0 * k;
      e.toc = e.toe;
      e.ttr = e.toe - 600.0 - std::round(100.0 * (1 + u(rng))) / 10.0;
      if (s.sys == System::BDS) {
        double sow = 0.0;
        e.toe.bdt(e.week, sow);
        e.toe_s = sow;
      } else {
        e.week = e.toe.week();
        e.toe_s = e.toe.tow();
      }
      e.af0 = 1e-3 * u(rng);
      e.af1 = 1e-11 * u(rng);
      e.af2 = k % 3 == 0 ? 0.0 : 1e-18 * u(rng);
      e.sqrt_a = 5400.0 + 1000.0 * u(rng);
      e.e = 0.05 * (1.0 + u(rng));
      e.i0 = 0.96 + 0.1 * u(rng);
      e.omega0 = 3.0 * u(rng);
      e.omega = 3.0 * u(rng);
      e.m0 = 3.0 * u(rng);
      e.delta_n = 5e-9 * u(rng);
      e.idot = 1e-10 * u(rng);
      e.omega_dot = -8e-9 + 1e-10 * u(rng);
      e.cuc = 1e-5 * u(rng);
      e.cus = 1e-5 * u(rng);
      e.crc = 400.0 * u(rng);
      e.crs = 400.0 * u(rng);
      e.cic = 1e-7 * u(rng);
      e.cis = 1e-7 * u(rng);
      e.tgd = {1e-8 * u(rng), s.sys == System::GAL || s.sys == System::BDS ? 1e-8 * u(rng) : 0.0};
      e.iode = iod(rng) % 256;
      e.iodc = s.sys == System::GAL ? 0 : iod(rng);
      e.health = k % 7 == 0 ? 1 : 0;
      e.accuracy_m = s.sys == System::GAL ? 3.12 : 2.0;
      e.code = s.sys == System::GAL ? (k % 2 ? 517 : 258) : (s.sys == System::BDS ? 0 : 1);
      e.l2p_flag = s.sys == System::GPS || s.sys == System::QZS ? k % 2 : 0;
      e.fit_interval_h = s.sys == System::GPS ? 4.0 : s.sys == System::QZS ? (k % 2 ? 4.0 : 2.0) : 0.0;
      nav.kepler.push_back(e);
    }
    GlonassEphemeris g;
    g.sat = {System::GLO, static_cast<uint8_t>(1 + k % 24)};
    g.toe = GpsTime::fromUtc({2024, 6, 29, 23, 15, 0.0}) + 1800.0 * k;
    g.tof = g.toe - 900.0;
    g.freq_channel = k % 14 - 7;
    g.health = k % 5 == 0 ? 1 : 0;
    g.age_days = k % 4;
    g.pos = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized() * 2.55e7;
    g.vel = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 3e3;
    g.acc = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 3e-6;
    g.tau_n = 1e-4 * u(rng);
    g.gamma_n = 1e-12 * u(rng);
    nav.glonass.push_back(g);
  }
  return nav;
}

TEST(RinexNavRoundTrip, SyntheticAllSystems) {
  std::mt19937 rng(42);
  const NavData nav = randomNav(rng);
  const NavData back = writeAndRead(nav);
  expectSameNav(nav, back);
  // And a second pass changes nothing at all.
  expectSameNav(back, writeAndRead(back));
}

TEST(RinexNavRoundTrip, WriterLayout) {
  std::mt19937 rng(7);
  NavData nav = randomNav(rng);
  nav.kepler.resize(2);
  nav.glonass.resize(1);
  std::stringstream ss;
  writeRinexNav(ss, nav);
  std::string line;
  std::getline(ss, line);
  EXPECT_EQ(line.substr(0, 9), "     3.04");
  EXPECT_EQ(line[20], 'N');
  EXPECT_EQ(line[40], 'M');
  EXPECT_EQ(line.substr(60), "RINEX VERSION / TYPE");
  bool saw_end = false;
  while (std::getline(ss, line)) {
    EXPECT_LE(line.size(), 80u) << line;
    if (line.size() > 60 && line.substr(60, 13) == "END OF HEADER") saw_end = true;
    if (saw_end && (line[0] == 'G' || line[0] == 'E' || line[0] == 'R')) {
      EXPECT_EQ(line.size(), 80u) << line;  // SV + epoch (23) + 3 x 19
    }
  }
  EXPECT_TRUE(saw_end);
}

// Edge cases the fuzz harness's round-trip check is sensitive to: toe_s = 604800 (the writer
// prints toe in the next week, shifting the transmission time by a week) and a BeiDou-only
// LEAP SECONDS value that becomes > 80 s after the BDT -> GPST conversion.
TEST(RinexNavRoundTrip, WeekEndToeAndBdsLeapSeconds) {
  const std::string text =
      "     3.02           N: GNSS NAV DATA    C: BEIDOU           RINEX VERSION / TYPE\n"
      "    70     4   573     6                                    LEAP SECONDS\n"
      "                                                            END OF HEADER\n"
      "C11 2019 04 27 23 59 59 5.142397712916D-04 4.822720001130D-11 0.000000000000D+00\n"
      "     1.000000000000D+00 3.683125000000D+02-2.525105236018D-09-2.795258832287D+00\n"
      "     1.201452687383D-05 2.179638249800D-04-4.153698682785D-07 5.282313154221D+03\n"
      "     6.048000000000D+05-9.546056389809D-08 2.896024146824D+00 1.001171767712D-07\n"
      "     9.599186642221D-01 1.714062500000D+01 2.199281951138D+00 3.538718873486D-09\n"
      "    -9.214669305369D-11                    6.940000000000D+02                   \n"
      "     2.000000000000D+00 0.000000000000D+00 1.420000028673D-08-1.039999997232D-08\n"
      "    -1.999000000000D+09 0.000000000000D+00                                      \n";
  std::istringstream in(text);
  Diagnostics diag;
  const NavData nav = readRinexNav(in, "edge.nav", diag);
  EXPECT_EQ(diag.count(), 0u);
  EXPECT_EQ(nav.leap_seconds, 84);
  ASSERT_EQ(nav.kepler.size(), 1u);
  EXPECT_EQ(nav.kepler[0].toe, GpsTime::fromBdt(695, 0.0));
  const NavData back = writeAndRead(nav);  // no warnings
  EXPECT_EQ(back.leap_seconds, 84);
  ASSERT_EQ(back.kepler.size(), 1u);
  // The same instants; toe is printed as 0 s of the next week rather than as 604800 s.
  EXPECT_EQ(back.kepler[0].toe, nav.kepler[0].toe);
  EXPECT_EQ(back.kepler[0].ttr, nav.kepler[0].ttr);
  EXPECT_DOUBLE_EQ(back.kepler[0].toe_s, 0.0);
}

TEST(RinexNavRoundTrip, RealFiles) {
  const auto root = dataRoot(CANYON_SOURCE_DIR);
  if (!root) GTEST_SKIP() << "skipped: data not found";
  int n = 0;
  for (const char* rel : {"gnss/rtklib_geonet_0759_3040_2005/07590920.05n",
                          "gnss/urbannav_hk_tst_20190428_rover_only/hksc1180.19n",
                          "gnss/urbannav_hk_tst_20190428_rover_only/hksc1180.19b",
                          "gnss/matrtklib_static_septentrio_2024/base.nav",
                          "imu/instinct_vn310_reachm2_static_20230629/reach-m2-01_raw_202306291111.nav"}) {
    const auto path = *root / rel;
    if (!std::filesystem::exists(path)) continue;
    SCOPED_TRACE(rel);
    Diagnostics diag;
    const NavData nav = readRinexNav(path.string(), diag);
    expectSameNav(nav, writeAndRead(nav));
    ++n;
  }
  if (n == 0) GTEST_SKIP() << "skipped: data not found";
}

}  // namespace
}  // namespace canyon::gnss

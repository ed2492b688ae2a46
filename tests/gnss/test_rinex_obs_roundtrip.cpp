// Read -> write RINEX 3.04 -> read reproduces every value (to the written 0.001) and flag.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <sstream>

#include "common/data_paths.h"
#include "gnss/rinex_obs.h"

namespace canyon::gnss {
namespace {

namespace fs = std::filesystem;

void expectSameValue(double a, double b, const char* what) {
  if (std::isnan(a) || std::isnan(b)) {
    EXPECT_EQ(std::isnan(a), std::isnan(b)) << what << ": " << a << " vs " << b;
  } else {
    EXPECT_NEAR(a, b, 5e-4) << what;
  }
}

/// Same epochs, satellites, signals, values and flags; signal order may differ.
void expectSameData(const ObsData& a, const ObsData& b) {
  ASSERT_EQ(a.epochs.size(), b.epochs.size());
  for (std::size_t i = 0; i < a.epochs.size(); ++i) {
    const ObsEpoch &ea = a.epochs[i], &eb = b.epochs[i];
    SCOPED_TRACE(ea.time.toString(7));
    ASSERT_EQ(ea.time, eb.time);
    EXPECT_EQ(ea.flag, eb.flag);
    EXPECT_NEAR(ea.rx_clock_offset_s, eb.rx_clock_offset_s, 1e-12);
    ASSERT_EQ(ea.sats.size(), eb.sats.size());
    for (std::size_t k = 0; k < ea.sats.size(); ++k) {
      const SatObs &sa = ea.sats[k], &sb = eb.sats[k];
      ASSERT_EQ(sa.sat, sb.sat);
      ASSERT_EQ(sa.signals.size(), sb.signals.size()) << sa.sat.toString();
      for (const SignalObs& x : sa.signals) {
        const SignalObs* y = sb.find(x.band, x.attr);
        ASSERT_NE(y, nullptr) << sa.sat.toString() << " " << x.code();
        expectSameValue(x.code_m, y->code_m, "code");
        expectSameValue(x.phase_cyc, y->phase_cyc, "phase");
        expectSameValue(x.doppler_hz, y->doppler_hz, "doppler");
        expectSameValue(x.cn0_dbhz, y->cn0_dbhz, "cn0");
        EXPECT_EQ(x.lli, y->lli) << sa.sat.toString() << " " << x.code();
        EXPECT_EQ(x.ssi, y->ssi) << sa.sat.toString() << " " << x.code();
      }
    }
  }
}

/// The types the writer can fill: C, L, D, S codes (no X channel numbers).
std::map<char, std::vector<std::string>> fillable(const std::map<char, std::vector<std::string>>& t) {
  std::map<char, std::vector<std::string>> out;
  for (const auto& [sys, codes] : t)
    for (const auto& c : codes)
      if (c.size() == 3 && std::string_view("CLDS").find(c[0]) != std::string_view::npos) {
        out[sys].push_back(c);
      }
  return out;
}

ObsData roundTrip(const ObsData& d, std::string* text = nullptr) {
  std::ostringstream out;
  writeRinexObs(out, d);
  if (text) *text = out.str();
  std::istringstream in(out.str());
  Diagnostics diag;
  ObsData back = readRinexObs(in, "written.obs", diag);
  EXPECT_EQ(diag.count(), 0u);
  for (const auto& w : diag.warnings()) ADD_FAILURE() << w.toString();
  return back;
}

void expectSameHeader(const ObsHeader& a, const ObsHeader& b) {
  EXPECT_DOUBLE_EQ(b.version, 3.04);
  EXPECT_EQ(a.marker_name, b.marker_name);
  EXPECT_EQ(a.receiver_type, b.receiver_type);
  EXPECT_EQ(a.antenna_type, b.antenna_type);
  EXPECT_TRUE(a.approx_pos.isApprox(b.approx_pos, 1e-12)) << b.approx_pos.transpose();
  EXPECT_TRUE((a.antenna_delta_hen - b.antenna_delta_hen).norm() < 1e-4);
  EXPECT_EQ(fillable(a.obs_types), b.obs_types);
  EXPECT_EQ(a.phase_shifts, b.phase_shifts);
  EXPECT_EQ(a.glonass_slots, b.glonass_slots);
  EXPECT_DOUBLE_EQ(a.interval_s, b.interval_s);
  EXPECT_EQ(a.leap_seconds, b.leap_seconds);
}

TEST(RinexObsRoundTrip, SyntheticDataWithoutHeaderTypes) {
  // Data made in memory, as the simulator makes it: the writer derives the types.
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ObsData d;
  d.header.marker_name = "SIM";
  d.header.approx_pos = {-2419215.8865, 5385498.5603, 2405403.6314};
  d.header.glonass_slots = {{1, 1}, {2, -4}, {24, 2}};
  GpsTime t = GpsTime::fromCalendar({2024, 1, 1, 0, 0, 0.0});
  for (int i = 0; i < 20; ++i, t = t + 0.1) {
    ObsEpoch e;
    e.time = t + 1e-7 * i;  // sub-second tags of 0.1 us resolution survive
    e.flag = i == 3 ? 1 : 0;
    e.rx_clock_offset_s = i % 2 ? 1e-4 * u(rng) : 0.0;
    for (System sys :
         {System::GPS, System::GLO, System::GAL, System::BDS, System::QZS, System::SBS, System::IRN}) {
      SatObs s;
      s.sat = {sys, static_cast<uint8_t>(1 + i % 30)};
      for (char band : {'1', '5'}) {
        if (sys == System::BDS && band == '1') band = '2';
        SignalObs g;
        g.band = band;
        g.attr = band == '5' ? 'Q' : 'C';
        g.code_m = 2.2e7 + 1e6 * u(rng);
        g.phase_cyc = (i % 5 == 4) ? kNaN : 1.1e8 + 1e7 * u(rng);
        g.doppler_hz = 4000.0 * u(rng);
        g.cn0_dbhz = 40.0 + 5.0 * u(rng);
        g.lli = static_cast<uint8_t>(i % 4);
        g.ssi = static_cast<uint8_t>(i % 10);
        s.signals.push_back(g);
      }
      e.sats.push_back(s);
    }
    d.epochs.push_back(e);
  }
  // Values in the file are rounded to 0.001: compare after a first pass.
  const ObsData once = roundTrip(d);
  expectSameData(d, once);
  expectSameData(once, roundTrip(once));
  EXPECT_EQ(once.header.glonass_slots, d.header.glonass_slots);
}

TEST(RinexObsRoundTrip, SsiWithoutPhaseAndLliOnBlankPhase) {
  ObsData d;
  d.header.obs_types['G'] = {"C1C", "L1C", "S1C", "C2W", "S2W"};  // no L2W column
  ObsEpoch e;
  e.time = GpsTime::fromCalendar({2020, 2, 29, 23, 59, 59.9999999});
  SatObs s;
  s.sat = {System::GPS, 7};
  SignalObs a;  // blank phase carrying LLI and SSI
  a.code_m = 2e7;
  a.lli = 1;
  a.ssi = 4;
  SignalObs b;  // SSI with only a code value to carry it
  b.band = '2';
  b.attr = 'W';
  b.code_m = 2e7 + 3.0;
  b.cn0_dbhz = 30.0;
  b.ssi = 3;
  s.signals = {a, b};
  e.sats.push_back(s);
  d.epochs.push_back(e);
  std::string text;
  const ObsData back = roundTrip(d, &text);
  expectSameData(d, back);
  EXPECT_EQ(back.header.obs_types.at('G'), d.header.obs_types.at('G')) << text;
  EXPECT_NE(text.find("> 2020 02 29 23 59 59.9999999  0  1"), std::string::npos) << text;
}

TEST(RinexObsRoundTrip, HeaderTypesNotCoveringTheDataAreReplaced) {
  ObsData d;
  d.header.obs_types['E'] = {"C1C", "L1C"};
  ObsEpoch e;
  SatObs s;
  s.sat = {System::GAL, 3};
  SignalObs g;
  g.band = '7';
  g.attr = 'Q';
  g.code_m = 2.5e7;
  g.doppler_hz = -12.5;
  s.signals = {g};
  e.sats.push_back(s);
  d.epochs.push_back(e);
  const ObsData back = roundTrip(d);
  expectSameData(d, back);
  EXPECT_EQ(back.header.obs_types.at('E'), (std::vector<std::string>{"C7Q", "D7Q"}));
}

TEST(RinexObsRoundTrip, RealFiles) {
  const auto root = dataRoot(CANYON_SOURCE_DIR);
  if (!root) GTEST_SKIP() << "skipped: data not found";
  for (const char* rel :
       {"gnss/matrtklib_static_septentrio_2024/rover.obs", "gnss/rtklib_geonet_0759_3040_2005/07590920.05o",
        "gnss/urbannav_hk_tst_20190428_rover_only/COM3_190428_124409.obs",
        "imu/instinct_vn310_reachm2_static_20230629/reach-m2-01_raw_202306291111.23O"}) {
    SCOPED_TRACE(rel);
    const fs::path p = *root / rel;
    if (!fs::exists(p)) GTEST_SKIP() << "skipped: data not found: " << p;
    Diagnostics diag;
    const ObsData a = readRinexObs(p.string(), diag);
    const ObsData b = roundTrip(a);
    expectSameData(a, b);
    expectSameHeader(a.header, b.header);
    // TIME OF FIRST OBS is written from the data (the Reach file's header disagrees with it).
    EXPECT_TRUE(b.header.has_first_obs);
    EXPECT_EQ(b.header.first_obs, a.epochs.front().time);
  }
}

TEST(RinexObsRoundTrip, WritesToAFile) {
  ObsData d;
  ObsEpoch e;
  e.time = GpsTime::fromCalendar({2024, 6, 24, 8, 20, 0.0});
  d.epochs.push_back(e);
  const fs::path p = fs::temp_directory_path() / "canyon_test_rinex_obs_roundtrip.obs";
  writeRinexObs(p.string(), d);
  Diagnostics diag;
  const ObsData back = readRinexObs(p.string(), diag);
  fs::remove(p);
  ASSERT_EQ(back.epochs.size(), 1u);
  EXPECT_EQ(back.epochs[0].time, e.time);
  EXPECT_THROW(writeRinexObs("/nonexistent-dir/x.obs", d), std::runtime_error);
}

}  // namespace
}  // namespace canyon::gnss

// The command-line contract of docs/cli.md, driven through the built executable: exit codes,
// messages naming file and line, --strict, --print-config, --summary and the output formats.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <vector>
#include <optional>
#include <sys/wait.h>
#include <unistd.h>

#include "common/data_paths.h"
#include "gnss/cn0_template.h"
#include "gnss/satellite_id.h"

namespace fs = std::filesystem;

namespace {

struct CliRun {
  int rc = -1;
  std::string out;  // stdout and stderr together
};

CliRun run(const std::string& args) {
  const std::string cmd = std::string(CANYON_EXE) + " " + args + " 2>&1";
  CliRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(p);
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

fs::path tmpDir() {
  fs::path d = fs::temp_directory_path() / ("canyon_cli_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

std::string malformed(const std::string& rel) { return std::string(CANYON_SOURCE_DIR) + "/tests/data/malformed/" + rel; }

// A small valid nav + obs pair cut from the GEONET set, or empty when data is missing.
std::optional<fs::path> geonet() {
  auto d = canyon::dataRoot(CANYON_SOURCE_DIR);
  if (!d) return std::nullopt;
  return *d / "gnss/rtklib_geonet_0759_3040_2005";
}

// A fresh folder tmpDir() / name with the dataset d/ simulated from a scenario YAML text; rc is
// simulate's exit status.
fs::path simulateInto(const std::string& name, const std::string& yaml, const std::string& args, int* rc) {
  const fs::path dir = tmpDir() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "scenario.yaml") << yaml;
  *rc = run("simulate --scenario " + (dir / "scenario.yaml").string() + " " + args + " --out " + (dir / "d").string()).rc;
  return dir;
}

// The first 40 s of the urban canyon, seed 1, without images, in tmpDir() / name: a street and a
// corner with NLOS signals of both kinds, changing and constant path length.
fs::path canyonStart(const std::string& name) {
  int rc = -1;
  const fs::path dir = simulateInto(name, "base: urban-canyon\ncamera:\n  rate_hz: 0.1\n", "--duration 40 --seed 1", &rc);
  EXPECT_EQ(rc, 0);
  return dir;
}

// The simulator's per-satellite labels, gnss/sky.csv, one row of fields per satellite and epoch:
// timestamp [ns], sat, elevation_deg, azimuth_deg, state (LOS/NLOS/blocked), tracked, cn0_dbhz, ...
std::vector<std::vector<std::string>> skyRows(const fs::path& file) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream f(file);
  std::string line;
  std::getline(f, line);  // header
  while (std::getline(f, line)) {
    std::stringstream ss(line);
    std::vector<std::string> c;
    for (std::string x; std::getline(ss, x, ',');) c.push_back(x);
    if (c.size() >= 7) rows.push_back(std::move(c));
  }
  return rows;
}

}  // namespace

TEST(Cli, UsageErrorsExit2) {
  EXPECT_EQ(run("").rc, 2);
  EXPECT_EQ(run("no-such-command").rc, 2);
  EXPECT_EQ(run("solve --no-such-flag").rc, 2);
  EXPECT_EQ(run("solve --mode spp").rc, 2);  // no inputs
  const CliRun r = run("solve --mode spp --rover x.obs --nav y.nav --out out.unknownext");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_EQ(run("solve --mode warp --rover a --nav b --out c.pos").rc, 2);
  EXPECT_EQ(run("solve --set nosuch.key=1 --print-config").rc, 2);
  EXPECT_EQ(run("--version").rc, 0);
  EXPECT_EQ(run("solve --help").rc, 0);
}

TEST(Cli, PrintConfigListsEveryKeyWithUnits) {
  const CliRun r = run("solve --preset pedestrian --set gnss.elevation_mask_deg=12.5 --print-config");
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("elevation_mask_deg: 12.5"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("[deg]"), std::string::npos);
  EXPECT_NE(r.out.find("preset: pedestrian"), std::string::npos);
  EXPECT_NE(r.out.find("max_speed_mps: 8"), std::string::npos);  // the preset's value shows
  // A config file is applied, and a flag wins over it.
  const fs::path d = tmpDir();
  std::ofstream(d / "c.yaml") << "gnss:\n  elevation_mask_deg: 20\n  systems: [G, E]\n";
  const CliRun f = run("solve --config " + (d / "c.yaml").string() + " --elevation-mask 7 --print-config");
  ASSERT_EQ(f.rc, 0) << f.out;
  EXPECT_NE(f.out.find("elevation_mask_deg: 7"), std::string::npos) << f.out;
  EXPECT_NE(f.out.find("systems: \"G,E\""), std::string::npos) << f.out;
  std::ofstream(d / "bad.yaml") << "gnss:\n  elevaton_mask_deg: 20\n";
  const CliRun b = run("solve --config " + (d / "bad.yaml").string() + " --print-config");
  EXPECT_EQ(b.rc, 3) << b.out;
  EXPECT_NE(b.out.find("elevaton_mask_deg"), std::string::npos);
}

TEST(Cli, UnusableInputExits3NamingFileAndLine) {
  const auto g = geonet();
  const std::string nav = g ? (*g / "07590920.05n").string() : malformed("nav/empty.nav");
  for (const char* f : {"obs/empty.obs", "obs/binary_junk.obs", "obs/header_only_no_end.obs"}) {
    const CliRun r = run("solve --mode spp --rover " + malformed(f) + " --nav " + nav + " --out /tmp/canyon_cli.pos");
    EXPECT_EQ(r.rc, 3) << f << ": " << r.out;
    EXPECT_NE(r.out.find(malformed(f)), std::string::npos) << r.out;
  }
  const CliRun m = run("solve --mode spp --rover " + malformed("obs/empty.obs") + " --nav /nonexistent.nav --out /tmp/x.pos");
  EXPECT_EQ(m.rc, 3) << m.out;
}

TEST(Cli, DamagedEpochIsAWarningAndStrictMakesItExit3) {
  const auto g = geonet();
  if (!g) GTEST_SKIP() << "skipped: data not found";
  // Damage one epoch of a real file: garbage in a pseudorange field of the 5th epoch.
  std::ifstream in(*g / "07590920.05o");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const std::size_t at = text.find(" 05  4  2  0  2  0.0000000");
  ASSERT_NE(at, std::string::npos);
  const std::size_t line2 = text.find('\n', at) + 1;
  text.replace(line2 + 2, 8, "XX#?.@!~");
  const fs::path d = tmpDir();
  std::ofstream(d / "damaged.05o") << text;
  const std::string base = "solve --mode spp --rover " + (d / "damaged.05o").string() + " --nav " +
                           (*g / "07590920.05n").string() + " --out " + (d / "o.pos").string();
  const CliRun ok = run(base + " --summary " + (d / "s.json").string());
  EXPECT_EQ(ok.rc, 0) << ok.out;
  EXPECT_NE(ok.out.find("warning"), std::string::npos) << ok.out;
  EXPECT_NE(ok.out.find("damaged.05o:"), std::string::npos) << ok.out;
  EXPECT_NE(ok.out.find("119 solutions"), std::string::npos) << ok.out;  // 120 epochs, one damaged
  std::ifstream js(d / "s.json");
  std::stringstream j;
  j << js.rdbuf();
  EXPECT_NE(j.str().find("\"warnings\": 1"), std::string::npos) << j.str();
  EXPECT_NE(j.str().find("\"gnss.elevation_mask_deg\": \"10\""), std::string::npos) << j.str();
  const CliRun strict = run(base + " --strict");
  EXPECT_EQ(strict.rc, 3) << strict.out;
  EXPECT_NE(strict.out.find("damaged.05o:"), std::string::npos) << strict.out;
}

TEST(Cli, SolveWritesEveryFormatAndEvalReadsThem) {
  const auto g = geonet();
  if (!g) GTEST_SKIP() << "skipped: data not found";
  const fs::path d = tmpDir();
  const std::string in = "--rover " + (*g / "07590920.05o").string() + " --nav " + (*g / "07590920.05n").string();
  for (const char* ext : {"pos", "csv", "nmea", "tum"}) {
    const CliRun r = run("solve --mode spp " + in + " --out " + (d / (std::string("o.") + ext)).string());
    ASSERT_EQ(r.rc, 0) << r.out;
    EXPECT_GT(fs::file_size(d / (std::string("o.") + ext)), 1000u) << ext;
  }
  // The header position of 0759 is within tens of metres of the truth: SPP must agree with it.
  const CliRun e = run("eval --truth " + (d / "o.pos").string() + " --solution " + (d / "o.csv").string() + " --json " +
                    (d / "m.json").string());
  ASSERT_EQ(e.rc, 0) << e.out;
  EXPECT_NE(e.out.find("120 matched"), std::string::npos) << e.out;
  EXPECT_TRUE(fs::exists(d / "m.json"));
  const CliRun rtk = run("solve --mode rtk " + in + " --base " + (*g / "30400920.05o").string() + " --out " +
                      (d / "r.pos").string());
  ASSERT_EQ(rtk.rc, 0) << rtk.out;
  EXPECT_NE(rtk.out.find("fix rate"), std::string::npos);
  EXPECT_EQ(run("eval --truth-point 35.16,139.61,70 --solution " + (d / "r.pos").string()).rc, 0);
  EXPECT_EQ(run("eval --truth-point 95,139.61,70 --solution " + (d / "r.pos").string()).rc, 2);
  EXPECT_EQ(run("eval --truth " + malformed("trajectory/empty.pos") + " --solution " + (d / "r.pos").string()).rc, 3);
}

// --events: every window restart with its cause. GEONET is 30 s data; with rtk.max_gap_s at 20 s
// each epoch after the first is a time gap, with the default 30 s none is.
TEST(Cli, EventsListWindowRestartsWithTheirCause) {
  const auto g = geonet();
  if (!g) GTEST_SKIP() << "skipped: data not found";
  const fs::path d = tmpDir();
  const std::string base = "solve --mode rtk --rover " + (*g / "07590920.05o").string() + " --nav " +
                           (*g / "07590920.05n").string() + " --base " + (*g / "30400920.05o").string() + " --out " +
                           (d / "r.pos").string() + " --events " + (d / "e.csv").string();
  auto lines = [&](const std::string& what) {
    std::ifstream f(d / "e.csv");
    std::string line;
    int n = 0, all = 0;
    std::getline(f, line);
    EXPECT_EQ(line.rfind("# canyon solve: estimator events", 0), 0u) << line;
    while (std::getline(f, line)) {
      ++all;
      n += line.find(what) != std::string::npos && line.rfind("1316,", 0) == 0;  // GPS week of 2005-04-02
    }
    EXPECT_EQ(n, all);
    return n;
  };
  const CliRun gaps = run(base + " --set rtk.max_gap_s=20 --summary " + (d / "s.json").string());
  ASSERT_EQ(gaps.rc, 0) << gaps.out;
  const int n = lines("time gap: window reset");
  EXPECT_GE(n, 110);  // 120 epochs; a few may lack a base pair or an SPP fix
  EXPECT_NE(gaps.out.find(std::to_string(n) + " window restarts"), std::string::npos) << gaps.out;
  std::ifstream js(d / "s.json");
  std::stringstream j;
  j << js.rdbuf();
  EXPECT_NE(j.str().find("\"time gap: window reset\": " + std::to_string(n)), std::string::npos) << j.str();
  const CliRun plain = run(base);
  ASSERT_EQ(plain.rc, 0) << plain.out;
  EXPECT_EQ(lines("window reset"), 0);
}

TEST(Cli, SimulateWritesADatasetFolder) {
  const fs::path dir = tmpDir() / "sim_open_sky";
  fs::remove_all(dir);
  const CliRun r = run("simulate --scenario open-sky --duration 1 --seed 2 --out " + dir.string());
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("canyon simulate: open-sky"), std::string::npos) << r.out;
  for (const char* f : {"scenario.yaml", "calib.yaml", "truth.csv", "imu0/data.csv", "cam0/data.csv", "gnss/rover.obs",
                        "gnss/base.obs", "gnss/nav.rnx", "gnss/sky.csv"})
    EXPECT_TRUE(fs::is_regular_file(dir / f)) << f;
  // The simulated observations solve.
  const CliRun s = run("solve --mode spp --rover " + (dir / "gnss/rover.obs").string() + " --nav " +
                       (dir / "gnss/nav.rnx").string() + " --out " + (dir / "spp.pos").string());
  EXPECT_EQ(s.rc, 0) << s.out;
  fs::remove_all(dir);
}

// Two processes on the same input write the same bytes. In a street canyon every outlier and fix
// decision amplifies the last bit of a sum, so any order taken from heap addresses (which differ
// from run to run) shows up here.
TEST(Cli, SolveIsRepeatableAcrossProcesses) {
  int rc = -1;
  const fs::path dir = simulateInto("repeatable", "base: urban-canyon\ncamera:\n  rate_hz: 0.1\n", "--duration 25", &rc);
  ASSERT_EQ(rc, 0);
  for (const char* mode : {"rtk", "rtk-ins"}) {
    std::string bytes[2];
    for (int i = 0; i < 2; ++i) {
      const fs::path out = dir / (std::string(mode) + std::to_string(i) + ".pos");
      const CliRun r = run(std::string("solve --mode ") + mode + " --dataset " + (dir / "d").string() + " --out " + out.string());
      ASSERT_EQ(r.rc, 0) << r.out;
      std::ifstream f(out);
      bytes[i].assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
    }
    EXPECT_GT(bytes[0].size(), 1000u) << mode;
    EXPECT_EQ(bytes[0], bytes[1]) << mode;
  }
  fs::remove_all(dir);
}

// Issue 5's outage scenario: the built-in tunnel (10 s without any satellite, from 30 s to 40 s)
// on a low-rise road, consumer MEMS IMU. rtk-ins carries the position through the tunnel on the
// IMU alone to within 1 m and is fixed again within 10 s of the satellites' return.
TEST(Cli, RtkInsBridgesTheTunnelAndFixesAgain) {
  int rc = -1;
  const fs::path dir = simulateInto(
      "tunnel", "base: tunnel\ncamera:\n  rate_hz: 0.1\ncity:\n  height_min_m: 3\n  height_max_m: 6\n", "--duration 60", &rc);
  ASSERT_EQ(rc, 0);
  ASSERT_EQ(run("solve --mode rtk-ins --dataset " + (dir / "d").string() + " --out " + (dir / "ri.pos").string()).rc, 0);
  ASSERT_EQ(run("eval --truth " + (dir / "d/truth.csv").string() + " --solution " + (dir / "ri.pos").string() +
                " --plots " + (dir / "p").string()).rc, 0);
  std::ifstream f(dir / "p/eval_epochs.csv");
  std::string line;
  std::getline(f, line);  // t_s,e_m,n_m,u_m,err_3d_m,q,...
  double t0 = -1.0, err_end = -1.0, first_fix_after = -1.0;
  int inside = 0, inside_imu_only = 0;
  while (std::getline(f, line)) {
    std::stringstream ss(line);
    std::string c[6];
    for (auto& x : c) std::getline(ss, x, ',');
    const double t = std::stod(c[0]), err = std::stod(c[4]);
    const int q = std::stoi(c[5]);
    if (t0 < 0) t0 = t;
    const double rel = t - t0;
    if (rel > 31.0 && rel < 39.5) {  // satellites along the road still reach the entry
      ++inside;
      inside_imu_only += q == 7;
      err_end = err;  // the last epoch before the exit
    }
    if (rel >= 39.5 && first_fix_after < 0 && q == 1) first_fix_after = rel;
  }
  EXPECT_GT(inside, 80);                  // a solution at every 10 Hz epoch in the tunnel
  EXPECT_EQ(inside_imu_only, inside);     // on the IMU alone
  EXPECT_GE(err_end, 0.0);
  EXPECT_LT(err_end, 1.0);
  EXPECT_GE(first_fix_after, 39.5);
  EXPECT_LT(first_fix_after, 50.0);
  // The IMU-only epochs report the window's covariance: it grows through the tunnel and covers
  // the error at its end (it was zero, claiming certainty where there is least).
  std::ifstream pos(dir / "ri.pos");
  double sod0 = -1.0, sigma_start = -1.0, sigma_end = -1.0;
  while (std::getline(pos, line)) {
    if (line.empty() || line[0] == '%') continue;
    std::stringstream ss(line);
    std::string date, hms;
    double lat, lon, h, sdn, sde, sdu;
    int q, ns;
    ss >> date >> hms >> lat >> lon >> h >> q >> ns >> sdn >> sde >> sdu;
    ASSERT_FALSE(ss.fail()) << line;
    const double sod = std::stod(hms.substr(0, 2)) * 3600 + std::stod(hms.substr(3, 2)) * 60 + std::stod(hms.substr(6));
    if (sod0 < 0) sod0 = sod;
    const double rel = sod - sod0, sigma = std::sqrt(sdn * sdn + sde * sde + sdu * sdu);
    if (rel > 31.0 && rel < 39.5 && q == 7) {
      if (sigma_start < 0) sigma_start = sigma;
      sigma_end = sigma;
    }
  }
  EXPECT_GT(sigma_start, 0.0);
  EXPECT_GT(sigma_end, 3.0 * sigma_start);
  EXPECT_LT(err_end, 3.0 * sigma_end) << "sigma " << sigma_end;
  fs::remove_all(dir);
}

// Every observation the window leaves out is an --events line naming the satellite and why:
// "code gate" and "Doppler gate" (rtk-ins, against the IMU prediction), "code outlier" and
// "phase outlier" with the band (both modes, the residual test after the solve). The rtk-ins
// Doppler gate takes out reflections whose path length changes as the car moves; the code
// outlier test takes out delayed code. Checked against the simulator's own labels (gnss/sky.csv:
// LOS / NLOS per satellite and epoch), both must hit NLOS satellites nearly always; the urban
// canyon's first 40 s hold a street and a corner with reflections of both kinds. Measured on
// them: Doppler gate 221 of 221 NLOS; code outliers 1144 of 1198 (rtk) and 690 of 711 (rtk-ins).
// Phase outliers are not checked: half of them are LOS phase that disagrees with a float the
// NLOS dragged. Without dropped epochs (none here; their satellites count apart) the lines add
// up to the summary's rejected_observations.
TEST(Cli, RejectionEventsAreMostlyNlosAndAddUpToTheCount) {
  const fs::path dir = canyonStart("dgate");
  ASSERT_TRUE(fs::exists(dir / "d/gnss/sky.csv"));
  // state by (0.1 s tick, sat)
  std::map<std::pair<int64_t, std::string>, std::string> state;
  for (const auto& c : skyRows(dir / "d/gnss/sky.csv")) state[{std::llround(std::stod(c[0]) * 1e-8), c[1]}] = c[4];
  ASSERT_GT(state.size(), 1000u);
  for (const std::string mode : {"rtk", "rtk-ins"}) {
    SCOPED_TRACE(mode);
    const CliRun r = run("solve --mode " + mode + " --dataset " + (dir / "d").string() + " --out " +
                         (dir / "s.pos").string() + " --events " + (dir / "e.csv").string() + " --summary " +
                         (dir / "s.json").string());
    ASSERT_EQ(r.rc, 0) << r.out;
    std::map<std::string, std::pair<int, int>> tally;  // kind -> (NLOS, other)
    int dropped_epochs = 0;
    std::string line;
    std::ifstream ev(dir / "e.csv");
    std::getline(ev, line);
    while (std::getline(ev, line)) {
      std::stringstream ss(line);
      std::string week, tow, what;
      std::getline(ss, week, ',');
      std::getline(ss, tow, ',');
      std::getline(ss, what);
      std::string kind;
      for (const char* k : {"code gate ", "Doppler gate ", "code outlier ", "phase outlier "})
        if (what.rfind(k, 0) == 0) kind = k;
      if (kind.empty()) {
        dropped_epochs += what.find("dropped") != std::string::npos;  // its satellites count apart
        continue;
      }
      const std::string sat = what.substr(kind.size(), 3);
      if (kind.find("outlier") != std::string::npos) EXPECT_EQ(what.substr(kind.size() + 3, 6), " band ") << what;
      // GPS time in ns is the simulator's timestamp (weeks of 604800 s since 1980-01-06).
      const double ns = (std::stod(week) * 604800.0 + std::stod(tow)) * 1e9;
      const auto it = state.find({std::llround(ns * 1e-8), sat});
      auto& [nlos, other] = tally[kind.substr(0, kind.size() - 1)];
      (it != state.end() && it->second == "NLOS" ? nlos : other) += 1;
    }
    ASSERT_EQ(dropped_epochs, 0) << "the sum below holds only without dropped epochs";
    std::ifstream js(dir / "s.json");
    std::stringstream j;
    j << js.rdbuf();
    int total = 0;
    for (const auto& [kind, n] : tally) {
      total += n.first + n.second;
      EXPECT_NE(j.str().find("\"" + kind + "\": " + std::to_string(n.first + n.second)), std::string::npos) << j.str();
    }
    EXPECT_NE(j.str().find("\"rejected_observations\": " + std::to_string(total)), std::string::npos) << j.str();
    const auto [code_nlos, code_other] = tally["code outlier"];
    EXPECT_GT(code_nlos, 300);
    EXPECT_GT(code_nlos, 9 * code_other) << code_nlos << " NLOS, " << code_other << " not";
    if (mode == "rtk") {
      EXPECT_EQ(tally.count("code gate") + tally.count("Doppler gate"), 0u);  // no IMU, no gates
    } else {
      const auto [dop_nlos, dop_other] = tally["Doppler gate"];
      EXPECT_GT(dop_nlos, 30);
      EXPECT_GT(dop_nlos, 9 * dop_other) << dop_nlos << " NLOS, " << dop_other << " not";
    }
  }
  fs::remove_all(dir);
}

// rtk-ins all but drops the code of signals more than a decibel past the C/N0 tolerance
// (rtk.inertial_cn0_slope_db). Its premise, checked on the simulated canyon against the
// simulator's labels: the template learned from the signals themselves (gnss/cn0_template.h)
// puts most NLOS signals, and few LOS ones, more than 3 dB below it. Measured on seed 1's 40 s:
// 2061 of 2581 NLOS signals (80 %) and 231 of 2130 LOS ones (11 %). The key must leave rtk alone.
// Seed 61 of the canyon: from the standstill on, rtk-ins sits about 10 m off (a wrong start held
// by its fixes) and rejects the LOS code that disagrees. Once the vehicle moves, the code of the
// last seconds agrees on the offset (estimator/bias_monitor.h) and the window is moved to it: the
// error after the move must be a fraction of the error before, and without the monitor the
// window stays off.
TEST(Cli, BiasMonitorMovesAWindowThatTheCodeCallsOff) {
  int rc = -1;
  const fs::path dir =
      simulateInto("bias", "base: urban-canyon\ncamera:\n  rate_hz: 0.1\n", "--duration 40 --seed 61", &rc);
  ASSERT_EQ(rc, 0);
  // 3D error by GPS time (ns) of a solution, from eval's per-epoch table.
  auto errors = [&](const std::string& tag, const std::string& set) {
    const fs::path pos = dir / (tag + ".pos"), ev = dir / (tag + ".csv");
    const CliRun r = run("solve --mode rtk-ins --dataset " + (dir / "d").string() + " --out " + pos.string() +
                         " --events " + ev.string() + set);
    EXPECT_EQ(r.rc, 0) << r.out;
    EXPECT_EQ(run("eval --truth " + (dir / "d/truth.csv").string() + " --solution " + pos.string() + " --plots " +
                  (dir / tag).string()).rc, 0);
    std::map<int64_t, double> err;
    std::ifstream f(dir / tag / "eval_epochs.csv");
    std::string line;
    std::getline(f, line);
    while (std::getline(f, line)) {
      std::stringstream ss(line);
      std::string c[5];
      for (auto& x : c) std::getline(ss, x, ',');
      err[std::llround(std::stod(c[0]) * 10.0)] = std::stod(c[4]);  // 0.1 s ticks
    }
    std::vector<int64_t> moves;
    std::ifstream e(ev);
    std::getline(e, line);
    while (std::getline(e, line))
      if (line.find("moved by") != std::string::npos)
        moves.push_back(std::llround((std::stod(line.substr(0, 4)) * 604800.0 + std::stod(line.substr(5))) * 10.0));
    return std::make_pair(err, moves);
  };
  const auto [err, moves] = errors("on", "");
  ASSERT_FALSE(moves.empty()) << "no move in 40 s";
  const int64_t m = moves.front();
  ASSERT_TRUE(err.count(m - 1) && err.count(m));
  EXPECT_GT(err.at(m - 1), 5.0) << "the window was not off before the move";
  EXPECT_LT(err.at(m), 0.3 * err.at(m - 1)) << err.at(m - 1) << " m before, " << err.at(m) << " m after";
  const auto [err_off, moves_off] = errors("off", " --set rtk.bias_monitor=off");
  EXPECT_TRUE(moves_off.empty());
  ASSERT_TRUE(err_off.count(m + 20));
  EXPECT_GT(err_off.at(m + 20), 2.0 * err.at(m + 20)) << "2 s after the move";
  fs::remove_all(dir);
}

TEST(Cli, Cn0CodeCutOfRtkInsLeavesOutMostlyNlos) {
  const fs::path dir = canyonStart("cn0cut");
  ASSERT_TRUE(fs::exists(dir / "d/gnss/sky.csv"));
  canyon::gnss::Cn0Template tmpl;
  int nlos_out = 0, nlos = 0, los_out = 0, los = 0;
  for (const auto& c : skyRows(dir / "d/gnss/sky.csv")) {
    if (c[5] != "1") continue;  // not tracked
    const auto sys = canyon::gnss::systemFromChar(c[1][0]);
    ASSERT_TRUE(sys.has_value()) << c[1];
    const double el = std::stod(c[2]) * M_PI / 180.0, cn0 = std::stod(c[6]);
    tmpl.observe(*sys, '1', el, cn0);
    const double d = tmpl.deficit(*sys, '1', el, cn0);
    if (!std::isfinite(d)) continue;
    const bool is_nlos = c[4] == "NLOS", out = d > 3.0;
    (is_nlos ? nlos : los) += 1;
    (is_nlos ? nlos_out : los_out) += out ? 1 : 0;
  }
  ASSERT_GT(nlos, 1000);
  ASSERT_GT(los, 1000);
  EXPECT_GT(nlos_out, 0.7 * nlos) << nlos_out << " of " << nlos << " NLOS";
  EXPECT_LT(los_out, 0.2 * los) << los_out << " of " << los << " LOS";

  std::string pos[2];
  for (int i = 0; i < 2; ++i) {
    const fs::path out = dir / ("rtk" + std::to_string(i) + ".pos");
    const CliRun r = run("solve --mode rtk --dataset " + (dir / "d").string() + " --out " + out.string() +
                         " --set rtk.inertial_cn0_slope_db=" + (i ? "0" : "0.5"));
    ASSERT_EQ(r.rc, 0) << r.out;
    std::ifstream f(out);
    std::stringstream b;
    for (std::string l; std::getline(f, l);)
      if (l.rfind('%', 0) != 0) b << l << '\n';
    pos[i] = b.str();
  }
  EXPECT_GT(pos[0].size(), 1000u);
  EXPECT_EQ(pos[0], pos[1]);
  fs::remove_all(dir);
}

TEST(Cli, SimulateErrors) {
  const fs::path dir = tmpDir();
  EXPECT_EQ(run("simulate --scenario no-such-scenario --out " + (dir / "x").string()).rc, 2);
  EXPECT_EQ(run("simulate --scenario open-sky").rc, 2);  // no --out
  EXPECT_EQ(run("simulate --duration -3 --out " + (dir / "x").string()).rc, 2);
  EXPECT_EQ(run("simulate --seed abc --out " + (dir / "x").string()).rc, 2);
  EXPECT_EQ(run("simulate --scenario " + (dir / "missing.yaml").string() + " --out " + (dir / "x").string()).rc, 3);
  const fs::path bad = dir / "bad_scenario.yaml";
  std::ofstream(bad) << "base: open-sky\ngnss:\n  rate_hz: 3\n  nlos:\n    enabld: true\n";
  const CliRun r = run("simulate --scenario " + bad.string() + " --out " + (dir / "x").string());
  EXPECT_EQ(r.rc, 3);
  EXPECT_NE(r.out.find("gnss.nlos.enabld"), std::string::npos) << r.out;
}

TEST(Cli, DemoSimulatesSolvesAndReportsEveryMode) {
  const fs::path dir = tmpDir() / "demo";
  fs::remove_all(dir);
  // Open sky, so that every mode has something to score in a few seconds.
  const CliRun r = run("demo --scenario open-sky --duration 15 --out " + dir.string());
  ASSERT_EQ(r.rc, 0) << r.out;
  for (const char* row : {"spp", "rtk, elevation model", "rtk, CMP model", "rtk-ins, elevation model", "D: rtk-ins-vision"})
    EXPECT_NE(r.out.find(row), std::string::npos) << row << "\n" << r.out;
  for (const char* f : {"report.md", "report.json", "dataset/truth.csv", "rtk_elevation.pos", "plots_rtk_elevation/error_cdf.png"})
    EXPECT_TRUE(fs::is_regular_file(dir / f)) << f;
  // rtk in open sky fixes and is centimetre-level against the antenna truth.
  std::ifstream j(dir / "report.json");
  const std::string json((std::istreambuf_iterator<char>(j)), std::istreambuf_iterator<char>());
  EXPECT_NE(json.find("\"mode\": \"rtk-ins\""), std::string::npos) << json;
  const CliRun e = run("eval --truth " + (dir / "dataset/truth.csv").string() + " --solution " +
                       (dir / "rtk_elevation.pos").string() + " --lever-arm 0,0,0.45 --json " + (dir / "e.json").string());
  ASSERT_EQ(e.rc, 0) << e.out;
  std::ifstream ej(dir / "e.json");
  const std::string ejs((std::istreambuf_iterator<char>(ej)), std::istreambuf_iterator<char>());
  const auto at = ejs.find("\"rms_3d_m\"");
  ASSERT_NE(at, std::string::npos) << ejs;
  EXPECT_LT(std::stod(ejs.substr(ejs.find(':', at) + 1)), 0.05) << ejs;
  fs::remove_all(dir);
}

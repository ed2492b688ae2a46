// Does the C/N0 deficit below the learned LOS template (gnss/cn0_template.h) pick out the large
// code errors of a real street canyon? On the Hong Kong TST drive (u-blox, GPS + BeiDou, 1 Hz,
// NovAtel SPAN truth; shared/data/gnss/urbannav_hk_tst_20190428_rover_only) each satellite's code
// residual is moved from the SPP fix to the true position,
//     r_true = r_spp - e . (p_spp - p_true)     (e: unit line of sight, ENU; first order),
// and the epoch's per-system median is removed (the receiver clock). The table gives, per deficit
// bin, how many signals fall in it and how large their errors at the truth are. The simulator's
// NLOS model (docs/simulator.md) is only as good as this agreement.
//
// A second table asks whether the C/N0's change since the previous epoch (same satellite and
// band, 1 s before) marks the large errors among the signals the deficit does not flag (less than
// 2 dB down). In the simulator NLOS C/N0 moves twice as much from epoch to epoch as LOS C/N0
// (docs/rtk_ins.md, "Session 12"); this is whether real NLOS does.
//
//     bench/cn0_deficit_real [DATA_ROOT]     (default: CANYON_DATA or ../shared/data)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "common/data_paths.h"
#include "common/diagnostics.h"
#include "common/geodesy.h"
#include "gnss/cn0_template.h"
#include "gnss/rinex_nav.h"
#include "gnss/rinex_obs.h"
#include "gnss/spp.h"

using namespace canyon;
using namespace canyon::gnss;

namespace {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

// Code errors at the truth binned by a key (the deficit, the C/N0 change), printed as a table.
struct ErrorTable {
  std::vector<double> edges;
  std::vector<std::vector<double>> err = std::vector<std::vector<double>>(edges.size() - 1);

  void add(double key, double e) {
    if (!std::isfinite(key)) return;
    const auto b = std::upper_bound(edges.begin(), edges.end(), key) - edges.begin() - 1;
    err[static_cast<std::size_t>(b)].push_back(e);
  }
  std::size_t total() const {
    std::size_t n = 0;
    for (const auto& v : err) n += v.size();
    return n;
  }
  void print(const char* key) const {
    std::printf("%-16s %7s %7s %12s %12s %12s\n", key, "signals", "share", "median |e| m", "90% |e| m", "|e| > 10 m");
    for (std::size_t b = 0; b + 1 < edges.size(); ++b) {
      std::vector<double> a;
      for (double x : err[b]) a.push_back(std::abs(x));
      const double big = static_cast<double>(std::count_if(a.begin(), a.end(), [](double x) { return x > 10.0; }));
      char label[32];
      if (b == 0) std::snprintf(label, sizeof label, "< %g", edges[1]);
      else if (b + 2 == edges.size()) std::snprintf(label, sizeof label, ">= %g", edges[b]);
      else std::snprintf(label, sizeof label, "%g to %g", edges[b], edges[b + 1]);
      std::printf("%-16s %7zu %6.1f%% %12.2f %12.2f %11.1f%%\n", label, a.size(),
                  total() ? 100.0 * static_cast<double>(a.size()) / static_cast<double>(total()) : 0.0,
                  quantile(a, 0.5), quantile(a, 0.9), a.empty() ? 0.0 : 100.0 * big / static_cast<double>(a.size()));
    }
  }
};

}  // namespace

int main(int argc, char** argv) {
  const auto root = argc > 1 ? std::optional<std::filesystem::path>(argv[1]) : dataRoot(CANYON_SOURCE_DIR);
  const auto dir = root ? *root / "gnss" / "urbannav_hk_tst_20190428_rover_only" : std::filesystem::path();
  if (!root || !std::filesystem::exists(dir)) {
    std::fprintf(stderr, "cn0_deficit_real: data not found (set CANYON_DATA or pass the data root)\n");
    return 2;
  }
  Diagnostics diag;
  const ObsData obs = readRinexObs((dir / "COM3_190428_124409.obs").string(), diag);
  NavData nav;
  for (const char* f : {"hksc1180.19n", "hksc1180.19b"}) nav.merge(readRinexNav((dir / f).string(), diag));
  nav.sortAndDedup();
  std::map<long, Eigen::Vector3d> truth;
  std::ifstream tf(dir / "groundTruth_TST.csv");
  for (std::string line; std::getline(tf, line);) {
    double w = 0, t = 0, la = 0, lo = 0, h = 0;
    if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf", &w, &t, &la, &lo, &h) == 5)
      truth[std::lround(t)] = geodeticToEcef({la * kDeg, lo * kDeg, h});
  }

  SppOptions opt;
  opt.systems_mask = (1u << systemIndex(System::GPS)) | (1u << systemIndex(System::BDS));
  SppSequence seq(opt);
  Cn0Template tmpl;
  ErrorTable by_deficit{{-1e9, 0, 2, 4, 6, 8, 1e9}};
  ErrorTable by_change{{0, 1, 2, 3, 5, 1e9}};  // |C/N0 - C/N0 1 s before|, signals < 2 dB down
  std::map<std::pair<SatId, char>, std::pair<double, double>> last_cn0;  // (tow, C/N0)
  int epochs = 0;
  for (const ObsEpoch& ep : obs.epochs) {
    const SppSolution sol = seq.solve(ep, nav);
    std::map<std::pair<SatId, char>, double> change;
    for (const SppSatellite& s : sol.sats) {
      if (!s.band) continue;
      auto& [t, c] = last_cn0[{s.sat, s.band}];
      if (ep.time.tow() - t < 1.5) change[{s.sat, s.band}] = std::abs(s.cn0_dbhz - c);
      t = ep.time.tow();
      c = s.cn0_dbhz;
    }
    for (const SppSatellite& s : sol.sats)
      if (s.band) tmpl.observe(s.sat.sys, s.band, s.el, s.cn0_dbhz);
    const auto it = truth.find(std::lround(ep.time.tow()));
    if (!sol.valid || it == truth.end()) continue;
    ++epochs;
    const Eigen::Vector3d d = ecefToEnu(sol.pos, it->second);
    struct Signal {
      double residual, deficit, change;  // residual at truth (m), dB, dB (NaN: no epoch before)
    };
    std::map<System, std::vector<Signal>> by_sys;
    for (const SppSatellite& s : sol.sats) {
      if (!s.band || !(s.note.empty() || s.excluded_by_raim)) continue;
      const Eigen::Vector3d e(std::cos(s.el) * std::sin(s.az), std::cos(s.el) * std::cos(s.az), std::sin(s.el));
      const auto c = change.find({s.sat, s.band});
      by_sys[s.sat.sys].push_back({s.residual_m - e.dot(d), tmpl.deficit(s.sat.sys, s.band, s.el, s.cn0_dbhz),
                                   c == change.end() ? NAN : c->second});
    }
    for (auto& [sys, v] : by_sys) {
      if (v.size() < 4) continue;  // too few for the clock
      std::vector<double> r;
      for (const Signal& x : v) r.push_back(x.residual);
      const double med = quantile(r, 0.5);
      for (const Signal& x : v) {
        by_deficit.add(x.deficit, x.residual - med);
        if (x.deficit < 2.0) by_change.add(x.change, x.residual - med);
      }
    }
  }
  std::printf("Hong Kong TST, %d epochs with truth, %zu GPS/BeiDou signals with a learned template\n", epochs,
              by_deficit.total());
  by_deficit.print("deficit dB");
  std::printf("\nthe %zu of them less than 2 dB down, by their C/N0 change since 1 s before\n", by_change.total());
  by_change.print("|dC/N0| dB");
  return 0;
}

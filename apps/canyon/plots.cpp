#include "apps/canyon/plots.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <stdexcept>

#include "common/geodesy.h"

namespace canyon::app {
namespace {

// Reads DIR/eval_epochs.csv and draws the four figures. Kept small and dependency-free beyond
// matplotlib; the Agg backend needs no display.
constexpr const char* kScript = R"PY(
import csv, sys, os
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
d = sys.argv[1]
rows = list(csv.DictReader(open(os.path.join(d, "eval_epochs.csv"))))
if not rows:
    sys.exit("no epochs to plot")
t0 = float(rows[0]["t_s"])
t = [float(r["t_s"]) - t0 for r in rows]
f = lambda k: [float(r[k]) for r in rows]
e, n, u, e3 = f("e_m"), f("n_m"), f("u_m"), f("err_3d_m")
q = [int(r["q"]) for r in rows]
fix = [i for i, v in enumerate(q) if v == 1]
fig, ax = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
ax[0].plot(t, e3, "k.", ms=2, label="3D")
ax[0].plot([t[i] for i in fix], [e3[i] for i in fix], "g.", ms=2, label="fixed")
ax[0].set_ylabel("3D error [m]"); ax[0].legend(); ax[0].grid(True)
for v, lab in ((e, "E"), (n, "N"), (u, "U")):
    ax[1].plot(t, v, ".", ms=2, label=lab)
ax[1].set_ylabel("error [m]"); ax[1].set_xlabel("time since start [s]"); ax[1].legend(); ax[1].grid(True)
fig.tight_layout(); fig.savefig(os.path.join(d, "error_3d_enu.png"), dpi=110); plt.close(fig)
fig = plt.figure(figsize=(6, 4.5))
s = sorted(e3); p = [(i + 1) / len(s) for i in range(len(s))]
h = sorted((a * a + b * b) ** 0.5 for a, b in zip(e, n))
plt.plot(s, p, label="3D"); plt.plot(h, p, label="horizontal")
plt.xscale("log"); plt.xlabel("error [m]"); plt.ylabel("fraction of epochs"); plt.grid(True, which="both"); plt.legend()
fig.tight_layout(); fig.savefig(os.path.join(d, "error_cdf.png"), dpi=110); plt.close(fig)
fig = plt.figure(figsize=(6, 6))
plt.plot(f("truth_e_m"), f("truth_n_m"), "k-", lw=1, label="truth")
plt.plot(f("sol_e_m"), f("sol_n_m"), "r.", ms=2, label="solution")
plt.axis("equal"); plt.xlabel("East [m]"); plt.ylabel("North [m]"); plt.grid(True); plt.legend()
fig.tight_layout(); fig.savefig(os.path.join(d, "trajectory.png"), dpi=110); plt.close(fig)
fig, ax = plt.subplots(figsize=(10, 4))
ax.plot(t, f("ns"), "b-", lw=1); ax.set_ylabel("satellites used", color="b"); ax.set_xlabel("time since start [s]")
ax2 = ax.twinx(); ax2.plot(t, f("gdop"), "r-", lw=1); ax2.set_ylabel("GDOP", color="r"); ax.grid(True)
fig.tight_layout(); fig.savefig(os.path.join(d, "sats_gdop.png"), dpi=110); plt.close(fig)
)PY";

}  // namespace

void writePlots(const std::string& dir, const std::vector<SolutionEpoch>& solution,
                const std::vector<SolutionEpoch>& truth, const MatchResult& match) {
  std::filesystem::create_directories(dir);
  std::map<int64_t, const SolutionEpoch*> by_time;
  for (const auto& s : solution) by_time[s.time.ns] = &s;
  std::vector<SolutionEpoch> sorted_truth = truth;
  std::sort(sorted_truth.begin(), sorted_truth.end(), [](const auto& a, const auto& b) { return a.time < b.time; });
  const Eigen::Vector3d origin = sorted_truth.front().pos;
  std::ofstream csv(dir + "/eval_epochs.csv");
  if (!csv) throw std::runtime_error("cannot write " + dir + "/eval_epochs.csv");
  csv << "t_s,e_m,n_m,u_m,err_3d_m,q,ns,gdop,sol_e_m,sol_n_m,truth_e_m,truth_n_m\n";
  for (const auto& err : match.errors) {
    auto it = by_time.find(err.time.ns);
    if (it == by_time.end()) continue;
    const SolutionEpoch& s = *it->second;
    const Eigen::Vector3d se = ecefToEnu(s.pos, origin);
    const Eigen::Vector3d te = sorted_truth.size() > 1 ? ecefToEnu(truthAt(sorted_truth, err.time).value_or(origin), origin)
                                                       : Eigen::Vector3d::Zero();
    csv << fmt::format("{:.3f},{:.4f},{:.4f},{:.4f},{:.4f},{},{},{:.2f},{:.3f},{:.3f},{:.3f},{:.3f}\n", err.time.seconds(),
                       err.enu.x(), err.enu.y(), err.enu.z(), err.enu.norm(), static_cast<int>(err.quality), s.num_sats,
                       s.gdop, se.x(), se.y(), te.x(), te.y());
  }
  csv.close();
  const std::string script = dir + "/.plot_eval.py";
  std::ofstream(script) << kScript;
  // Debian's interpreter first: python3-matplotlib is installed for it, while a python3 earlier
  // on PATH (pyenv, a virtualenv) may lack it.
  const char* python = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string cmd = fmt::format("{} '{}' '{}' 2>&1", python, script, dir);
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) throw std::runtime_error("cannot run python3 for the plots");
  std::string output;
  char buf[256];
  while (fgets(buf, sizeof buf, p)) output += buf;
  const int rc = pclose(p);
  std::filesystem::remove(script);
  if (rc != 0) throw std::runtime_error("plotting failed (needs python3-matplotlib): " + output);
}

}  // namespace canyon::app

// Scores the front-end's dynamic-feature rejection on a simulated dataset (canyon simulate):
// every tracked feature against the ground-truth labels (vision/feature_scoring.h), for the
// dual validation and for the detector alone (every feature in a region rejected). Prints one
// markdown row per border setting, then why movers were missed and parked features lost.
//
//   frontend_sim_report DIR [--detector oracle|oracle-boxes|oracle-moving|PATH]
//       [--every-frame] [--frames N] [--margin PX] [--motion PX] [--epipolar PX] [--label TEXT]
//       [--baseline FRAMES] [--sigmas K]     (FrontendOptions::baseline_frames / _noise_sigmas)
//       [--sigmas2 K]                        (two-frame DynamicFilterOptions::noise_sigmas)
//       [--no-track-labels] [--epipolar-decides] [--forward-only] [--isotropic] [--no-chain]
//                                            (switch off labels_by_track, reprojection_decides,
//                                             reprojection_both_ways, reprojection_anisotropic,
//                                             baseline_chain)
//       [--no-rebase] [--hold-run N] [--hold N]  (FrontendOptions::baseline_rebase,
//                                             dynamic_hold_min_run, dynamic_hold_frames)
//       [--support R] [--support-fraction F] [--support-peers N]
//                                            (FrontendOptions::region_support_ratio, _fraction,
//                                             _min_peers; --support 0: off)
//       [--object-test] [--object-min-z Z] [--object-min-features N]
//                                            (DynamicFilterOptions::object_test, object_min_z, _min_features)
//       [--dump FILE]                        (one CSV row per observation: truth, distance to
//                                             the nearest other label, class, both tests)
//       [--motion-dump FILE]                 (one CSV row per metric camera motion the filter used,
//                                             two-frame and long-baseline, with the truth motion
//                                             from truth.csv and calib.yaml's T_b_c)
//
// oracle: the labels' pixels of every dynamic-class object, moving or parked; oracle-boxes:
// their bounding boxes (what a box detector marks); oracle-moving: moving objects only. The
// detector runs on keyframes (the front-end's mask provider) and its mask is propagated in
// between, as in the pipeline; --every-frame gives it every frame instead.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <time.h>

#include "common/diagnostics.h"
#include "common/geodesy.h"
#include "config/calibration_yaml.h"
#include "solution/readers.h"
#include "vision/detector.h"
#include "vision/feature_scoring.h"
#include "vision/frontend.h"
#include "vision/image_source.h"
#include "vision/oracle_detector.h"

using namespace canyon;
using namespace canyon::vision;

namespace {

struct Args {
  std::string dir, detector = "oracle", label;
  bool every_frame = false;
  long frames = 0;
  int margin = 0;
  double motion = -1, epipolar = -1;
  int baseline = -1;
  double sigmas = -1, sigmas2 = -1;
  bool chain = true, rebase = true;
  int hold_run = -1, hold = -1;
  double support = -1, support_fraction = -1;
  int support_peers = -1;
  bool track_labels = true, reprojection_decides = true, both_ways = true, anisotropic = true;
  std::string dump;  // per-observation CSV for analysis
  std::string motion_dump;  // per-motion CSV against the truth
  bool object_test = false;
  double object_min_z = -1;
  int object_min_features = -1;
};

// Chebyshev distance from px to the nearest pixel of another label id (max_r + 1 if none).
int edgeDistance(const cv::Mat& label16, cv::Point2f px, int max_r) {
  const int u = std::clamp(static_cast<int>(std::lround(px.x)), 0, label16.cols - 1);
  const int v = std::clamp(static_cast<int>(std::lround(px.y)), 0, label16.rows - 1);
  const uint16_t id = label16.at<uint16_t>(v, u);
  for (int r = 1; r <= max_r; ++r)
    for (int y = std::max(0, v - r); y <= std::min(label16.rows - 1, v + r); ++y)
      for (int x = std::max(0, u - r); x <= std::min(label16.cols - 1, u + r); ++x)
        if ((std::abs(y - v) == r || std::abs(x - u) == r) && label16.at<uint16_t>(y, x) != id) return r;
  return max_r + 1;
}

double pct(const std::vector<float>& v, double q) {
  std::vector<float> s;
  for (float x : v)
    if (std::isfinite(x)) s.push_back(x);
  if (s.empty()) return std::nan("");
  std::sort(s.begin(), s.end());
  return s[std::min(s.size() - 1, static_cast<std::size_t>(q * static_cast<double>(s.size())))];
}

double processCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Camera-to-world poses of cam0 at the truth epochs (ENU at the first epoch), by stamp.
std::map<int64_t, Eigen::Isometry3d> truthCameraPoses(const std::string& dir) {
  Diagnostics diag;
  const std::vector<SolutionEpoch> truth = readTrajectory(dir + "/truth.csv", diag);
  const Calibration calib = config::readCalibration(dir + "/calib.yaml");
  std::map<int64_t, Eigen::Isometry3d> poses;
  if (truth.empty() || calib.cameras.empty()) return poses;
  for (const SolutionEpoch& e : truth) {
    Eigen::Isometry3d T_w_b = Eigen::Isometry3d::Identity();
    T_w_b.linear() = e.q_enu_body.toRotationMatrix();
    T_w_b.translation() = ecefToEnu(e.pos, truth.front().pos);
    poses[e.time.ns] = T_w_b * calib.cameras[0].T_b_c;
  }
  return poses;
}

// --motion-dump: every metric camera motion the filter used (two-frame PnP, long baselines)
// against the truth; rotation error as a rotation vector (deg), translation error (m), both in
// the current camera frame. With --no-chain it also writes what the chain of the two-frame
// PnP motions would have been ("chain-unused"; frames where the filter ran none break it).
struct MotionDump {
  FILE* f;
  std::map<int64_t, Eigen::Isometry3d> truth;
  std::deque<int64_t> stamps;                          // back(): this frame
  std::deque<std::optional<Eigen::Isometry3d>> links;  // two-frame PnP motions, back(): into this frame

  MotionDump(const std::string& path, const std::string& dir)
      : f(std::fopen(path.c_str(), "w")), truth(truthCameraPoses(dir)) {
    if (!f) throw InputError(path, 0, "cannot write");
    std::fprintf(f, "frame,frames,kind,model,static,t_x,t_y,t_z,dt_x,dt_y,dt_z,dr_x,dr_y,dr_z\n");
  }
  ~MotionDump() { std::fclose(f); }

  void row(long frame, int frames, const char* kind, MotionModel model, const Eigen::Isometry3d& est,
           const Eigen::Isometry3d& t, int static_count) {
    const Eigen::AngleAxisd dr(est.linear() * t.linear().transpose());
    const Eigen::Vector3d rv = dr.axis() * dr.angle() / kDeg, dt = est.translation() - t.translation();
    const Eigen::Vector3d& tt = t.translation();
    std::fprintf(f, "%ld,%d,%s,%s,%d,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f\n", frame, frames, kind,
                 toString(model), static_count, tt.x(), tt.y(), tt.z(), dt.x(), dt.y(), dt.z(), rv.x(), rv.y(), rv.z());
  }

  void add(long frame, int64_t stamp, const FrontendFrame& out) {
    stamps.push_back(stamp);
    links.push_back(out.pnp_ok ? std::optional<Eigen::Isometry3d>(out.T_c1_c0) : std::nullopt);
    while (stamps.size() > 16) stamps.pop_front(), links.pop_front();
    const int n = static_cast<int>(stamps.size());
    auto truthMotion = [&](int frames) -> std::optional<Eigen::Isometry3d> {
      const auto p1 = truth.find(stamps.back()), p0 = truth.find(stamps[n - 1 - frames]);
      if (p1 == truth.end() || p0 == truth.end()) return std::nullopt;
      return p1->second.inverse() * p0->second;
    };
    if (n >= 2 && out.pnp_ok)
      if (auto t = truthMotion(1)) row(frame, 1, "pnp", out.model, out.T_c1_c0, *t, 0);
    for (const BaselineMotion& b : out.baselines) {
      const auto t = b.frames < n ? truthMotion(b.frames) : std::nullopt;
      if (!t) continue;
      if (b.pnp_ok) row(frame, b.frames, b.chained ? "chain" : "pnp", b.model, b.T_c1_c0, *t, b.static_count);
      if (b.chained) continue;
      Eigen::Isometry3d c = Eigen::Isometry3d::Identity();
      bool ok = true;
      for (int k = n - b.frames; k < n && ok; ++k) ok = links[k].has_value(), c = ok ? *links[k] * c : c;
      if (ok) row(frame, b.frames, "chain-unused", b.model, c, *t, b.static_count);
    }
  }
};

void printScore(const Args& a, int border, const DynamicScore& s) {
  std::printf("| %s | %d | %ld | %ld | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %ld |\n", a.label.c_str(), border,
              s.moving(), s.parked(), s.precision(), s.recall(), s.parkedKept(), s.detectorPrecision(),
              s.detectorRecall(), s.detectorParkedKept(), s.observations[static_cast<int>(FeatureTruth::kBorder)]);
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto val = [&]() -> std::string {
      if (i + 1 >= argc) throw UsageError(k + " needs a value");
      return argv[++i];
    };
    if (k == "--detector") a.detector = val();
    else if (k == "--every-frame") a.every_frame = true;
    else if (k == "--frames") a.frames = std::stol(val());
    else if (k == "--margin") a.margin = std::stoi(val());
    else if (k == "--motion") a.motion = std::stod(val());
    else if (k == "--epipolar") a.epipolar = std::stod(val());
    else if (k == "--label") a.label = val();
    else if (k == "--baseline") a.baseline = std::stoi(val());
    else if (k == "--sigmas") a.sigmas = std::stod(val());
    else if (k == "--dump") a.dump = val();
    else if (k == "--motion-dump") a.motion_dump = val();
    else if (k == "--sigmas2") a.sigmas2 = std::stod(val());
    else if (k == "--no-track-labels") a.track_labels = false;
    else if (k == "--no-chain") a.chain = false;
    else if (k == "--no-rebase") a.rebase = false;
    else if (k == "--hold-run") a.hold_run = std::stoi(val());
    else if (k == "--support") a.support = std::stod(val());
    else if (k == "--support-fraction") a.support_fraction = std::stod(val());
    else if (k == "--support-peers") a.support_peers = std::stoi(val());
    else if (k == "--hold") a.hold = std::stoi(val());
    else if (k == "--epipolar-decides") a.reprojection_decides = false;
    else if (k == "--forward-only") a.both_ways = false;
    else if (k == "--isotropic") a.anisotropic = false;
    else if (k == "--object-test") a.object_test = true;
    else if (k == "--object-min-z") a.object_min_z = std::stod(val());
    else if (k == "--object-min-features") a.object_min_features = std::stoi(val());
    else if (!k.starts_with("--") && a.dir.empty()) a.dir = k;
    else {
      std::fprintf(stderr, "unknown argument %s\n", k.c_str());
      return 2;
    }
  }
  if (a.dir.empty()) {
    std::fprintf(stderr, "usage: frontend_sim_report DIR [--detector oracle|oracle-boxes|oracle-moving|PATH] ...\n");
    return 2;
  }
  if (a.label.empty()) a.label = a.detector + (a.every_frame ? ", every frame" : "");
  try {
    FrontendOptions fo;
    fo.mask_margin_px = a.margin;
    if (a.motion > 0) fo.filter.motion_threshold_px = a.motion;
    if (a.epipolar > 0) fo.filter.epipolar_threshold_px = a.epipolar;
    if (a.baseline >= 0) fo.baseline_frames = a.baseline;
    if (a.sigmas >= 0) fo.baseline_noise_sigmas = a.sigmas;
    if (a.sigmas2 >= 0) fo.filter.noise_sigmas = a.sigmas2;
    fo.labels_by_track = a.track_labels;
    fo.baseline_chain = a.chain;
    fo.baseline_rebase = a.rebase;
    if (a.hold_run >= 0) fo.dynamic_hold_min_run = a.hold_run;
    if (a.support >= 0) fo.region_support_ratio = a.support;
    if (a.support_fraction >= 0) fo.region_support_fraction = a.support_fraction;
    if (a.support_peers >= 0) fo.region_support_min_peers = a.support_peers;
    if (a.hold >= 0) fo.dynamic_hold_frames = a.hold;
    fo.filter.reprojection_decides = a.reprojection_decides;
    fo.filter.reprojection_both_ways = a.both_ways;
    fo.filter.reprojection_anisotropic = a.anisotropic;
    fo.filter.object_test = a.object_test;
    if (a.object_min_z >= 0) fo.filter.object_min_z = a.object_min_z;
    if (a.object_min_features >= 0) fo.filter.object_min_features = a.object_min_features;
    Frontend fe = Frontend::fromCalibrationFile(a.dir + "/calib.yaml", fo);

    std::unique_ptr<Detector> det;
    if (a.detector.starts_with("oracle")) {
      OracleOptions oo;
      oo.shape = a.detector == "oracle-boxes" ? OracleShape::kBoxes : OracleShape::kPixels;
      oo.moving_only = a.detector == "oracle-moving";
      det = std::make_unique<OracleDetector>(a.dir, oo);
    } else if (a.detector != "none") {
      DetectorOptions d;
      d.model_path = a.detector;
      det = makeDetector(d);
    }
    std::vector<double> det_ms;
    double det_cpu_ms = 0.0, det_cpu_last = 0.0;
    long det_objects = 0;
    auto runDetector = [&](const StereoFrame& f) -> cv::Mat {
      const double c0 = processCpuMs();
      DetectionResult r = det->detectAt(f.stamp_ns, f.left);
      det_cpu_last = processCpuMs() - c0;
      det_cpu_ms += det_cpu_last;
      det_ms.push_back(r.total_ms);
      for (const auto& d : r.detections) det_objects += d.dynamic_class;
      return r.mask;
    };
    if (det && !a.every_frame)
      fe.setMaskProvider([&](const StereoFrame& f) -> std::optional<cv::Mat> { return runDetector(f); });

    const ObjectTable objects = readObjectList(a.dir);
    Diagnostics diag;
    StereoFolderSource src(a.dir, diag);
    ScoringOptions s0, s2, s5;
    s2.border_px = 2;
    s5.border_px = 5;
    DynamicScore score0, score2, score5;
    long by_model[4][4] = {};
  // Long-baseline test on parked / mover observations (border 2): [parked, mover][epipolar
  // failed, motion failed (reprojection), motion failed (flow), cheirality failed, run]
  long base_fail[2][5] = {};
  std::vector<float> parked_epi_ratio, parked_mot_ratio, mover_epi_ratio, mover_mot_ratio;  // [model][parked obs, parked lost, mover obs, mover missed], border 2
    std::vector<double> fe_ms;
    double fe_cpu_ms = 0.0;
    long frames = 0, keyframes = 0;
    int models[4] = {0, 0, 0, 0};
    FILE* dump = a.dump.empty() ? nullptr : std::fopen(a.dump.c_str(), "w");
    if (dump)
      std::fprintf(dump, "frame,id,truth,obj,edge,cls,held,region,src,model,len,flow,has_pt,depth,epi,epi_lim,epi_f,mtest,mot,mot_lim,"
                         "mot_f,bframes,bmodel,bepi,bepi_lim,bepi_f,bmtest,bmot,bmot_lim,bmot_f,obj_z,obj_f,along,across,dshift\n");
    std::unique_ptr<MotionDump> mdump;
    if (!a.motion_dump.empty()) mdump = std::make_unique<MotionDump>(a.motion_dump, a.dir);
    while (auto f = src.next()) {
      if (a.frames > 0 && frames >= a.frames) break;
      const cv::Mat mask = det && a.every_frame ? runDetector(*f) : cv::Mat();
      const double c0 = processCpuMs();
      const FrontendFrame out = fe.process(*f, mask);
      fe_cpu_ms += processCpuMs() - c0 - (det && !a.every_frame && out.mask_source == MaskSource::kProvider ? det_cpu_last : 0.0);
      fe_ms.push_back(out.timing.total_ms - out.timing.mask_ms);
      keyframes += out.keyframe.keyframe;
      ++models[static_cast<int>(out.model)];
      if (mdump) mdump->add(frames, f->stamp_ns, out);
      const cv::Mat label = readLabelImage(a.dir, f->stamp_ns, 0);
      scoreFrame(out, label, objects, s0, score0);
      scoreFrame(out, label, objects, s2, score2);
      scoreFrame(out, label, objects, s5, score5);
      for (const FrameFeature& ft : out.features) {
        if (ft.cls() == FeatureClass::kNew) continue;
        const FeatureTruth t = featureTruth(label, ft.px_left, objects, s2);
        if (dump) {
          const FeatureTruth t0 = featureTruth(label, ft.px_left, objects, s0);
          const int u = std::clamp(static_cast<int>(std::lround(ft.px_left.x)), 0, label.cols - 1);
          const int v = std::clamp(static_cast<int>(std::lround(ft.px_left.y)), 0, label.rows - 1);
          const FeatureDecision& d = ft.decision;
          const BaselineTest& b = d.baseline;
          std::fprintf(dump, "%ld,%llu,%s,%u,%d,%s,%d,%d,%s,%s,%d,%.3f,%d,%.2f,%.3f,%.3f,%d,%d,%.3f,%.3f,%d,%d,%s,%.3f,%.3f,%d,%d,%.3f,%.3f,%d,%.3f,%d,%.3f,%.3f,%.3f\n",
                       frames, static_cast<unsigned long long>(ft.id), toString(t0), label.at<uint16_t>(v, u),
                       edgeDistance(label, ft.px_left, 12), toString(ft.cls()), ft.held ? 1 : 0, ft.region,
                       toString(out.mask_source), toString(out.model), ft.track_length,
                       std::hypot(ft.flow_px.x, ft.flow_px.y), ft.has_right ? 1 : 0, ft.depth_m, d.epipolar_px,
                       d.epipolar_limit_px, d.epipolar_failed && d.epipolar_decides ? 1 : 0, static_cast<int>(d.motion_test), d.motion_px,
                       d.motion_limit_px, d.motion_failed ? 1 : 0, b.frames, toString(b.model), b.epipolar_px,
                       b.epipolar_limit_px, b.epipolar_failed && b.epipolar_decides ? 1 : 0, static_cast<int>(b.motion_test), b.motion_px,
                       b.motion_limit_px, b.motion_failed ? 1 : 0, d.object_z, d.object_failed ? 1 : 0,
                       d.reprojection_along_px, d.reprojection_across_px, d.depth_shift_px);
        }
        long* m = by_model[static_cast<int>(out.model)];
        if (t == FeatureTruth::kParked) ++m[0], m[1] += !ft.usable();
        if (t == FeatureTruth::kMoving) ++m[2], m[3] += ft.cls() != FeatureClass::kDynamic;
        const BaselineTest& b = ft.decision.baseline;
        if ((t == FeatureTruth::kParked || t == FeatureTruth::kMoving) && ft.region && b.frames > 0) {
          const int k = t == FeatureTruth::kParked ? 0 : 1;
          base_fail[k][0] += b.epipolar_failed;
          base_fail[k][1] += b.motion_failed && b.motion_test == MotionTest::kReprojection;
          base_fail[k][2] += b.motion_failed && b.motion_test == MotionTest::kFlow;
          base_fail[k][3] += b.motion_failed && b.motion_test == MotionTest::kCheirality;
          ++base_fail[k][4];
          auto& er = k == 0 ? parked_epi_ratio : mover_epi_ratio;
          auto& mr = k == 0 ? parked_mot_ratio : mover_mot_ratio;
          if (std::isfinite(b.epipolar_px)) er.push_back(static_cast<float>(b.epipolar_px / b.epipolar_limit_px));
          if (b.motion_test == MotionTest::kReprojection || b.motion_test == MotionTest::kFlow)
            mr.push_back(static_cast<float>(b.motion_px / b.motion_limit_px));
        }
      }
      ++frames;
    }
    if (dump) std::fclose(dump);
    mdump.reset();
    std::printf("| detector | border px | mover obs | parked obs | precision | recall | parked kept | "
                "detector-only precision | detector-only recall | detector-only parked kept | border obs |\n"
                "|---|---|---|---|---|---|---|---|---|---|---|\n");
    printScore(a, 0, score0);
    printScore(a, 2, score2);
    printScore(a, 5, score5);
    const DynamicScore& s = score2;
    std::printf("\nframes %ld, keyframes %ld, detector calls %zu (%.1f dynamic objects each, median %.1f ms); "
                "models none/zero-flow/homography/epipolar %d/%d/%d/%d\n",
                frames, keyframes, det_ms.size(),
                det_ms.empty() ? 0.0 : static_cast<double>(det_objects) / static_cast<double>(det_ms.size()),
                median(det_ms), models[0], models[1], models[2], models[3]);
    const double n = static_cast<double>(std::max(1L, frames));
    std::printf("front-end per frame (without the detector): wall median %.1f ms, process CPU mean %.1f ms; "
                "detector process CPU mean %.1f ms per call\n",
                median(fe_ms), fe_cpu_ms / n, det_ms.empty() ? 0.0 : det_cpu_ms / static_cast<double>(det_ms.size()));
    std::printf("border 2: scene obs %ld, flagged %ld (on movers %ld, scene %ld, parked %ld; false flags held %ld), "
                "movers removed (dynamic+outlier) %.3f\n",
                s.observations[0], s.flagged, s.flagged_moving, s.flagged_scene, s.flagged_parked, s.flagged_held,
                s.moving() ? static_cast<double>(s.moving_removed) / static_cast<double>(s.moving()) : 0.0);
    std::printf("missed movers: outside every region %ld, unverified %ld, in a region and passed the tests %ld "
                "(motion residual p50 %.2f / p90 %.2f px)\n",
                s.miss_outside_region, s.miss_unverified, s.miss_passed, pct(s.miss_passed_motion_px, 0.5),
                pct(s.miss_passed_motion_px, 0.9));
    std::printf("parked features not kept: epipolar failed %ld, motion failed %ld, other %ld\n",
                s.parked_epipolar_failed, s.parked_motion_failed, s.parked_other);
    for (int k = 0; k < 2; ++k)
      std::printf("long baseline on %s candidates: run %ld, epipolar failed %ld, reprojection failed %ld, flow failed "
                  "%ld, cheirality failed %ld; residual/limit p50 / p90: epipolar %.2f / %.2f, motion %.2f / %.2f\n",
                  k == 0 ? "parked" : "mover", base_fail[k][4], base_fail[k][0], base_fail[k][1], base_fail[k][2],
                  base_fail[k][3], pct(k == 0 ? parked_epi_ratio : mover_epi_ratio, 0.5),
                  pct(k == 0 ? parked_epi_ratio : mover_epi_ratio, 0.9), pct(k == 0 ? parked_mot_ratio : mover_mot_ratio, 0.5),
                  pct(k == 0 ? parked_mot_ratio : mover_mot_ratio, 0.9));
    for (int m = 1; m < 4; ++m)
      std::printf("model %s: parked lost %ld of %ld, movers missed %ld of %ld\n", toString(static_cast<MotionModel>(m)),
                  by_model[m][1], by_model[m][0], by_model[m][3], by_model[m][2]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "frontend_sim_report: %s\n", e.what());
    return 3;
  }
  return 0;
}

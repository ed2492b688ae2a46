#include "vision/dynamic_filter.h"

#include <algorithm>

#include <fmt/format.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "vision/static_motion.h"

namespace canyon::vision {
namespace {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(std::clamp(q, 0.0, 1.0) * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

cv::Point2d cvPt(const Eigen::Vector2d& v) { return {v.x(), v.y()}; }

constexpr double kMinAngleFlowPx = 5.0;  ///< static features measuring the epipolar-line angle noise

Eigen::Vector2d applyH(const Eigen::Matrix3d& H, const Eigen::Vector2d& x) {
  const Eigen::Vector3d y = H * x.homogeneous();
  return y.head<2>() / y.z();
}

}  // namespace

const char* toString(FeatureClass c) {
  switch (c) {
    case FeatureClass::kNew: return "new";
    case FeatureClass::kStatic: return "static";
    case FeatureClass::kCandidateKept: return "candidate-kept";
    case FeatureClass::kDynamic: return "dynamic";
    case FeatureClass::kOutlier: return "outlier";
    case FeatureClass::kUnverified: return "unverified";
  }
  return "?";
}

const char* toString(MotionModel m) {
  switch (m) {
    case MotionModel::kNone: return "none";
    case MotionModel::kZeroFlow: return "zero-flow";
    case MotionModel::kHomography: return "homography";
    case MotionModel::kEpipolar: return "epipolar";
  }
  return "?";
}

std::string FeatureDecision::reason() const {
  std::string s = toString(cls);
  const char* test = motion_test == MotionTest::kFlow           ? "flow"
                     : motion_test == MotionTest::kReprojection ? "reprojection"
                     : motion_test == MotionTest::kCheirality   ? "cheirality"
                                                                : nullptr;
  if (!std::isnan(epipolar_px))
    s += fmt::format(": epipolar {:.2f} px{}", epipolar_px,
                     !epipolar_failed ? "" : epipolar_decides ? " (failed)" : " (over its limit; reprojection decides)");
  if (test && motion_test == MotionTest::kCheirality) {
    s += fmt::format("{} cheirality Z0 {:.1f}{}", std::isnan(epipolar_px) ? ":" : ",", depth0_m,
                     motion_failed ? " (failed)" : "");
  } else if (test) {
    s += fmt::format("{} {} {:.2f} px, limit {:.2f}{}", std::isnan(epipolar_px) ? ":" : ",", test, motion_px,
                     motion_limit_px, motion_failed ? " (failed)" : "");
  }
  if (baseline.frames > 0) {
    s += fmt::format("; over {} frames ({})", baseline.frames, toString(baseline.model));
    if (!std::isnan(baseline.epipolar_px))
      s += fmt::format(": epipolar {:.2f} px, limit {:.2f}{}", baseline.epipolar_px, baseline.epipolar_limit_px,
                       baseline.epipolar_failed ? " (failed)" : "");
    const char* btest = baseline.motion_test == MotionTest::kFlow           ? "flow"
                        : baseline.motion_test == MotionTest::kReprojection ? "reprojection"
                        : baseline.motion_test == MotionTest::kCheirality   ? "cheirality"
                                                                            : nullptr;
    if (btest)
      s += fmt::format("{} {} {:.2f} px, limit {:.2f}{}", std::isnan(baseline.epipolar_px) ? ":" : ",", btest,
                       baseline.motion_px, baseline.motion_limit_px, baseline.motion_failed ? " (failed)" : "");
  }
  if (object_failed) s += fmt::format("; object test failed (pooled |z| {:.2f})", object_z);
  return s;
}

int FilterResult::count(FeatureClass c) const {
  return static_cast<int>(std::count_if(decisions.begin(), decisions.end(),
                                        [c](const FeatureDecision& d) { return d.cls == c; }));
}

DynamicFilter::DynamicFilter(const CameraModel& camera, DynamicFilterOptions options)
    : fx_(camera.fx()), fy_(camera.fy()), cx_(camera.cx()), cy_(camera.cy()), options_(options) {}

Eigen::Vector2d DynamicFilter::toPx(const Eigen::Vector2d& xn) const {
  return {fx_ * xn.x() + cx_, fy_ * xn.y() + cy_};
}

namespace {
/// d.motion_z from the signed residual and the limit ellipse.
void setZ(FeatureDecision& d, bool anisotropic) {
  const Eigen::Vector2d& v = d.motion_vec_px;
  if (!v.allFinite() || !(d.limit_along_px > 0) || !(d.limit_across_px > 0)) {
    d.motion_z = Eigen::Vector2d::Constant(FeatureDecision::kNaN);
    return;
  }
  if (!anisotropic || d.along_dir.squaredNorm() < 0.5) {
    d.motion_z = v / (anisotropic ? d.limit_along_px : d.motion_limit_px);
    return;
  }
  const Eigen::Vector2d u = d.along_dir, w(-u.y(), u.x());
  d.motion_z = (v.dot(u) / d.limit_along_px) * u + (v.dot(w) / d.limit_across_px) * w;
}

void classify(FeatureDecision& d) {
  const bool failed = d.twoFrameFailed();
  if (d.region) d.cls = failed ? FeatureClass::kDynamic : FeatureClass::kCandidateKept;
  else d.cls = failed ? FeatureClass::kOutlier : FeatureClass::kStatic;
}
}  // namespace

FilterResult DynamicFilter::apply(const std::vector<FilterFeature>& in,
                                 const std::optional<Eigen::Isometry3d>& known_motion) const {
  FilterResult r;
  r.decisions.resize(in.size());
  std::vector<std::size_t> stat;
  std::vector<double> flow;
  for (std::size_t i = 0; i < in.size(); ++i) {
    r.decisions[i].id = in[i].id;
    r.decisions[i].region = in[i].region;
    r.decisions[i].cls = in[i].has_prev ? FeatureClass::kUnverified : FeatureClass::kNew;
    if (in[i].has_prev && in[i].region == 0) {
      stat.push_back(i);
      flow.push_back((toPx(in[i].xn_cur) - toPx(in[i].xn_prev)).norm());
    }
  }
  r.static_count = static_cast<int>(stat.size());
  if (r.static_count < options_.min_static) return r;
  r.median_static_flow_px = quantile(flow, 0.5);
  if (r.median_static_flow_px < options_.zero_flow_px) {
    r.model = MotionModel::kZeroFlow;
    testFlow(in, r);
    applyNoiseFloor(in, r);
    return r;
  }
  std::vector<cv::Point2d> a, b;
  for (std::size_t i : stat) {
    a.push_back(cvPt(toPx(in[i].xn_prev)));
    b.push_back(cvPt(toPx(in[i].xn_cur)));
  }
  const cv::Mat Hcv = cv::findHomography(a, b, cv::RANSAC, options_.ransac_threshold_px, cv::noArray(), 2000,
                                         options_.ransac_confidence);
  if (!Hcv.empty()) {
    Eigen::Matrix3d H;
    cv::cv2eigen(Hcv, H);
    std::vector<double> res;
    for (std::size_t i : stat) res.push_back((applyH(H, toPx(in[i].xn_prev)) - toPx(in[i].xn_cur)).norm());
    if (quantile(res, options_.degenerate_quantile) < options_.degenerate_parallax_px) {
      r.model = MotionModel::kHomography;
      r.H = H;
      testFlow(in, r);
      testPnpInHomography(in, stat, known_motion, r);
      applyNoiseFloor(in, r);
      return r;
    }
  }
  testEpipolar(in, stat, known_motion, r);
  applyNoiseFloor(in, r);
  return r;
}

void DynamicFilter::applyNoiseFloor(const std::vector<FilterFeature>& in, FilterResult& r) const {
  if (options_.noise_sigmas <= 0.0 || r.model == MotionModel::kNone) return;
  std::vector<double> epi, ang, flow, reproj;
  // Parallax: the flow left after the rotation, |x1 - pi(R x0)| (the whole flow without a
  // rotation estimate). An error of the estimated translation direction turns the epipolar
  // line of x0 about pi(R x0), where a point at infinity would be, so it moves x1 across its
  // line in proportion to the parallax, not to the rotational part of the flow.
  const bool rot = r.model == MotionModel::kEpipolar;
  auto flowPx = [&](const FilterFeature& q) {
    if (!rot) return (toPx(q.xn_cur) - toPx(q.xn_prev)).norm();
    const Eigen::Vector3d y = r.R_c1_c0 * q.xn_prev.homogeneous();
    return y.z() > 0 ? (toPx(q.xn_cur) - toPx(y.head<2>() / y.z())).norm() : (toPx(q.xn_cur) - toPx(q.xn_prev)).norm();
  };
  for (std::size_t i = 0; i < in.size(); ++i) {
    const FeatureDecision& d = r.decisions[i];
    if (!in[i].has_prev || in[i].region != 0) continue;
    if (std::isfinite(d.epipolar_px)) {
      epi.push_back(d.epipolar_px);
      // Across-line residual per px of flow: an error of the estimated motion direction turns
      // every epipolar line by a small angle about the epipole, which moves a point by that
      // angle times its flow; only long flows measure it above the pixel noise.
      if (const double fl = flowPx(in[i]); fl >= kMinAngleFlowPx) ang.push_back(d.epipolar_px / fl);
    }
    if (d.motion_test == MotionTest::kFlow) flow.push_back(d.motion_px);
    if (d.motion_test == MotionTest::kReprojection) reproj.push_back(d.motion_px);
  }
  // 1-D normal: median |d| = 0.6745 sigma; norm of a 2-D normal: median = 1.1774 sigma.
  const double s_epi = epi.size() >= static_cast<std::size_t>(options_.min_static) ? 1.4826 * quantile(epi, 0.5) : 0.0;
  const double s_flow = flow.size() >= static_cast<std::size_t>(options_.min_static) ? quantile(flow, 0.5) / 1.1774 : 0.0;
  const double s_rep =
      reproj.size() >= static_cast<std::size_t>(options_.min_pnp) ? quantile(reproj, 0.5) / 1.1774 : 0.0;
  const double s_ang = ang.size() >= static_cast<std::size_t>(options_.min_static) ? 1.4826 * quantile(ang, 0.5) : 0.0;
  r.sigma_epipolar_px = s_epi;
  r.sigma_motion_px = std::max(s_flow, s_rep);
  const double k = options_.noise_sigmas;
  for (std::size_t i = 0; i < in.size(); ++i) {
    FeatureDecision& d = r.decisions[i];
    if (!in[i].has_prev) continue;
    const double scale = d.region ? 1.0 : options_.outlier_threshold_scale;
    if (std::isfinite(d.epipolar_px)) {
      const double base = options_.epipolar_threshold_px;
      d.epipolar_limit_px = std::max({base, k * s_epi, k * s_ang * flowPx(in[i])}) * scale;
      d.epipolar_failed = d.epipolar_px > d.epipolar_limit_px;
    }
    if (d.motion_test == MotionTest::kFlow || d.motion_test == MotionTest::kReprojection) {
      // The fixed part of the limit (the depth allowance of the reprojection test stays).
      const double base = d.motion_test == MotionTest::kFlow ? options_.motion_threshold_px
                                                             : options_.reprojection_threshold_px;
      const double sigma = d.motion_test == MotionTest::kFlow ? s_flow : s_rep;
      const double inc = (std::max(base, k * sigma) - base) * scale;
      if (d.motion_test == MotionTest::kReprojection && std::isfinite(d.depth_shift_px)) {
        const double tau = base * scale + inc;
        const double c = std::max(tau, std::isfinite(d.epipolar_limit_px) ? d.epipolar_limit_px : 0.0);
        d.motion_limit_px = reprojectionLimit(d.motion_px, d.reprojection_along_px, d.reprojection_across_px,
                                              tau + 2.0 * d.depth_shift_px, c);
        d.limit_along_px = tau + 2.0 * d.depth_shift_px;
        d.limit_across_px = c;
      } else {
        d.motion_limit_px += inc;
        d.limit_along_px = d.limit_across_px = d.motion_limit_px;
      }
      d.motion_failed = d.motion_px > d.motion_limit_px;
      setZ(d, options_.reprojection_anisotropic || d.motion_test == MotionTest::kFlow);
    }
    if (d.cls != FeatureClass::kNew && d.cls != FeatureClass::kUnverified) classify(d);
  }
}

void combineBaseline(FeatureDecision& d, const FeatureDecision& far, MotionModel model, int frames) {
  if (frames <= 0 || model == MotionModel::kNone || far.cls == FeatureClass::kNew ||
      far.cls == FeatureClass::kUnverified)
    return;
  BaselineTest& b = d.baseline;
  b.frames = frames;
  b.model = model;
  b.epipolar_px = far.epipolar_px;
  b.epipolar_limit_px = far.epipolar_limit_px;
  b.motion_px = far.motion_px;
  b.motion_limit_px = far.motion_limit_px;
  b.motion_test = far.motion_test;
  b.epipolar_failed = far.epipolar_failed;
  b.motion_failed = far.motion_failed;
  b.epipolar_decides = far.epipolar_decides;
  b.motion_z = far.motion_z;
  if (!d.region) return;
  if (d.cls == FeatureClass::kUnverified) d.cls = far.cls;
  else if (d.cls == FeatureClass::kCandidateKept && b.failed()) d.cls = FeatureClass::kDynamic;
}

void objectLevelTest(std::vector<FeatureDecision>& decisions, const DynamicFilterOptions& o) {
  if (!o.object_test) return;
  // The residual each feature is judged by: the long-baseline one where it ran.
  auto zOf = [](const FeatureDecision& d) -> Eigen::Vector2d {
    if (d.baseline.frames > 0 && d.baseline.motion_z.allFinite()) return d.baseline.motion_z;
    return d.motion_z;
  };
  std::vector<double> comp;
  for (const FeatureDecision& d : decisions) {
    if (d.region || (d.cls != FeatureClass::kStatic && d.cls != FeatureClass::kOutlier)) continue;
    const Eigen::Vector2d z = zOf(d);
    if (!z.allFinite()) continue;
    comp.push_back(std::abs(z.x()) * o.outlier_threshold_scale);
    comp.push_back(std::abs(z.y()) * o.outlier_threshold_scale);
  }
  const double sigma_z =
      comp.size() >= 2u * static_cast<std::size_t>(o.min_static) ? 1.4826 * quantile(comp, 0.5) : 1.0 / 3.0;
  std::vector<std::vector<std::size_t>> by_region(256);
  for (std::size_t i = 0; i < decisions.size(); ++i) {
    const FeatureDecision& d = decisions[i];
    if (!d.region || (d.cls != FeatureClass::kCandidateKept && d.cls != FeatureClass::kDynamic)) continue;
    if (zOf(d).allFinite()) by_region[d.region].push_back(i);
  }
  for (const auto& idx : by_region) {
    const int n = static_cast<int>(idx.size());
    if (n < std::max(1, o.object_min_features)) continue;
    std::vector<double> zx, zy;
    for (std::size_t i : idx) {
      const Eigen::Vector2d z = zOf(decisions[i]);
      zx.push_back(z.x());
      zy.push_back(z.y());
    }
    const Eigen::Vector2d m(quantile(zx, 0.5), quantile(zy, 0.5));
    const double mz = m.norm();
    for (std::size_t i : idx) decisions[i].object_z = mz;
    if (mz < o.object_min_z || mz * std::sqrt(static_cast<double>(n)) / (1.2533 * sigma_z) <= o.object_chi) continue;
    int agree = 0;
    for (std::size_t i : idx) agree += zOf(decisions[i]).dot(m) > 0.0 ? 1 : 0;
    if (agree < o.object_agreement * n) continue;
    for (std::size_t i : idx) {
      FeatureDecision& d = decisions[i];
      if (zOf(d).dot(m) <= 0.0) continue;
      d.object_failed = true;
      d.cls = FeatureClass::kDynamic;
    }
  }
}

void DynamicFilter::testFlow(const std::vector<FilterFeature>& in, FilterResult& r) const {
  for (std::size_t i = 0; i < in.size(); ++i) {
    if (!in[i].has_prev) continue;
    FeatureDecision& d = r.decisions[i];
    d.motion_test = MotionTest::kFlow;
    d.motion_vec_px = toPx(in[i].xn_cur) - applyH(r.H, toPx(in[i].xn_prev));
    d.motion_px = d.motion_vec_px.norm();
    d.motion_limit_px = options_.motion_threshold_px * (d.region ? 1.0 : options_.outlier_threshold_scale);
    d.limit_along_px = d.limit_across_px = d.motion_limit_px;
    d.along_dir.setZero();
    d.motion_failed = d.motion_px > d.motion_limit_px;
    setZ(d, true);
    classify(d);
  }
}

void DynamicFilter::testPnpInHomography(const std::vector<FilterFeature>& in, const std::vector<std::size_t>& stat,
                                        const std::optional<Eigen::Isometry3d>& known, FilterResult& r) const {
  // H fits most static features when they are far (facades), yet a slow translation still
  // gives near objects (a parked car at the kerb) parallax that H reads as motion. The metric
  // motion from PnP on the static stereo points holds for any translation, zero included.
  const double f = 0.5 * (fx_ + fy_);
  std::optional<StaticMotion> m;
  if (known) m = StaticMotion{*known, static_cast<int>(stat.size())};
  else
    m = estimateStaticMotion(in, stat, options_.ransac_threshold_px / f, options_.ransac_confidence,
                             options_.min_pnp);
  if (!m) return;
  const Eigen::Matrix3d R = m->T_c1_c0.linear();
  const Eigen::Vector3d t = m->T_c1_c0.translation();
  r.pnp_ok = true;
  r.pnp_inliers = m->inliers;
  r.T_c1_c0 = m->T_c1_c0;
  for (std::size_t i = 0; i < in.size(); ++i)
    if (in[i].has_prev && reprojectionTest(in[i], R, t, r.decisions[i])) classify(r.decisions[i]);
}

bool DynamicFilter::reprojectionTest(const FilterFeature& q, const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                                     FeatureDecision& d) const {
  const double scale = d.region ? 1.0 : options_.outlier_threshold_scale;
  // Residual of the observation x_obs against the point P (camera frame a) moved into frame b
  // by (Rab, tab), and its limit: the fixed part plus twice the shift that one sigma of P's
  // stereo depth causes (the same ray one sigma deeper).
  struct Res {
    double r = 0, along = 0, across = 0, delta = 0, limit = 0, a = 0, c = 0;
    Eigen::Vector2d rv = Eigen::Vector2d::Zero(), dir = Eigen::Vector2d::Zero();
  };
  auto test = [&](const Eigen::Vector3d& P, double sigma, const Eigen::Matrix3d& Rab, const Eigen::Vector3d& tab,
                  const Eigen::Vector2d& x_obs, Res& o) {
    const double z = P.z();
    if (z <= 0.0) return false;
    const Eigen::Vector3d p1 = Rab * P + tab, p1s = Rab * (P * ((z + sigma) / z)) + tab;
    if (p1.z() <= 0.0 || p1s.z() <= 0.0) return false;
    const Eigen::Vector2d u = toPx(p1.head<2>() / p1.z()), us = toPx(p1s.head<2>() / p1s.z());
    const Eigen::Vector2d rv = toPx(x_obs) - u, dv = us - u;
    o.r = rv.norm();
    o.delta = dv.norm();
    o.along = o.delta > 1e-9 ? std::abs(rv.dot(dv)) / o.delta : o.r;
    o.across = std::sqrt(std::max(0.0, o.r * o.r - o.along * o.along));
    const double tau = options_.reprojection_threshold_px * scale;
    o.a = tau + 2.0 * o.delta;
    o.c = std::max(tau, d.epipolar_limit_px);
    o.limit = reprojectionLimit(o.r, o.along, o.across, o.a, o.c);
    o.rv = rv;
    o.dir = o.delta > 1e-9 ? Eigen::Vector2d(dv / o.delta) : Eigen::Vector2d::Zero();
    return true;
  };
  Res f, b;
  const bool fwd = q.p_prev_c && test(*q.p_prev_c, q.depth_sigma_m, R, t, q.xn_cur, f);
  // Backward: the current stereo point moved back into the previous frame. The two stereo
  // points are independent measurements; a static feature with one bad disparity (a wrong
  // stereo match) fails only the direction that uses it, a moving one fails both.
  const bool bwd = options_.reprojection_both_ways && q.p_cur_c &&
                   test(*q.p_cur_c, q.depth_sigma_cur_m, R.transpose(), -R.transpose() * t, q.xn_prev, b);
  if (!fwd && !bwd) return false;
  const Res& u = fwd && (!bwd || f.r / f.limit <= b.r / b.limit) ? f : b;  // the direction closer to static
  d.motion_test = MotionTest::kReprojection;
  d.motion_px = u.r;
  d.motion_limit_px = u.limit;
  d.reprojection_along_px = u.along;
  d.reprojection_across_px = u.across;
  d.depth_shift_px = u.delta;
  d.motion_failed = d.motion_px > d.motion_limit_px;
  // Backward residuals (old frame) of a mover point the other way: flip to the forward sense.
  d.motion_vec_px = &u == &f ? u.rv : Eigen::Vector2d(-u.rv);
  d.along_dir = u.dir;
  d.limit_along_px = u.a;
  d.limit_across_px = u.c;
  setZ(d, options_.reprojection_anisotropic);
  return true;
}

double DynamicFilter::reprojectionLimit(double r, double along, double across, double a, double c) const {
  // Depth noise moves the prediction along the ray's image (the epipolar line) only, so the
  // allowance is an ellipse: a (fixed part + 2 depth shifts) along that line, c (the fixed
  // part, or the epipolar test's own limit where that is larger) across it. Returned: its
  // radius in the direction of the residual, so that "r > limit" is the test.
  if (!options_.reprojection_anisotropic || r < 1e-12) return a;
  const double ca = along / r, sa = across / r;
  return 1.0 / std::sqrt(ca * ca / (a * a) + sa * sa / (c * c));
}

void DynamicFilter::testEpipolar(const std::vector<FilterFeature>& in, const std::vector<std::size_t>& stat,
                                 const std::optional<Eigen::Isometry3d>& known, FilterResult& r) const {
  const double f = 0.5 * (fx_ + fy_);
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity(), E;
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  bool have_motion = false;
  std::optional<StaticMotion> pnp;
  if (known) {
    pnp = StaticMotion{*known, static_cast<int>(stat.size())};
    r.f_inliers = static_cast<int>(stat.size());
  } else {
    std::vector<cv::Point2d> na, nb;
    for (std::size_t i : stat) {
      na.push_back(cvPt(in[i].xn_prev));
      nb.push_back(cvPt(in[i].xn_cur));
    }
    // The calibrated form of F: E by 5-point RANSAC (5 DOF rather than F's 7, so it does not
    // bend to the noise of one image part), with local optimisation of the consensus set.
    const cv::Mat I3 = cv::Mat::eye(3, 3, CV_64F);
    std::vector<uchar> inl;
    cv::Mat Ecv = cv::findEssentialMat(na, nb, I3, cv::USAC_ACCURATE, options_.ransac_confidence,
                                       options_.ransac_threshold_px / f, 1000, inl);
    if (Ecv.rows < 3 || Ecv.cols != 3 || inl.size() != stat.size()) return;  // all stay kUnverified
    Ecv = Ecv.rowRange(0, 3).clone();
    r.f_inliers = static_cast<int>(std::count(inl.begin(), inl.end(), uchar{1}));
    if (r.f_inliers < options_.min_static) return;
    cv::cv2eigen(Ecv, E);
    cv::Mat Rcv, tcv;
    std::vector<uchar> pose_mask = inl;
    if (cv::recoverPose(Ecv, na, nb, I3, Rcv, tcv, pose_mask) > 0) {
      cv::cv2eigen(Rcv, R);
      cv::cv2eigen(tcv, t);
      have_motion = true;
    }
    // Metric camera motion from the static inliers with stereo points; it then also gives the
    // epipolar geometry, E = [t]x R, tied down by the depths as well.
    std::vector<std::size_t> inliers;
    for (std::size_t k = 0; k < stat.size(); ++k)
      if (inl[k]) inliers.push_back(stat[k]);
    pnp = estimateStaticMotion(in, inliers, options_.ransac_threshold_px / f, options_.ransac_confidence,
                               options_.min_pnp);
  }
  if (pnp) {
    R = pnp->T_c1_c0.linear();
    t = pnp->T_c1_c0.translation();
    r.pnp_ok = have_motion = true;
    r.pnp_inliers = pnp->inliers;
    r.T_c1_c0 = pnp->T_c1_c0;
    Eigen::Matrix3d tx;
    tx << 0, -t.z(), t.y(), t.z(), 0, -t.x(), -t.y(), t.x(), 0;
    E = tx * R;
  }
  r.model = MotionModel::kEpipolar;
  r.R_c1_c0 = R;
  Eigen::Matrix3d Kinv;
  Kinv << 1.0 / fx_, 0, -cx_ / fx_, 0, 1.0 / fy_, -cy_ / fy_, 0, 0, 1;
  r.F = Kinv.transpose() * E * Kinv;

  for (std::size_t i = 0; i < in.size(); ++i) {
    const FilterFeature& q = in[i];
    if (!q.has_prev) continue;
    FeatureDecision& d = r.decisions[i];
    const double scale = d.region ? 1.0 : options_.outlier_threshold_scale;
    const Eigen::Vector2d x0 = toPx(q.xn_prev), x1 = toPx(q.xn_cur);
    const Eigen::Vector3d l = r.F * x0.homogeneous();
    d.epipolar_px = std::abs(x1.homogeneous().dot(l)) / std::max(1e-12, l.head<2>().norm());
    d.epipolar_limit_px = options_.epipolar_threshold_px * scale;
    d.epipolar_failed = d.epipolar_px > d.epipolar_limit_px;

    if (r.pnp_ok && reprojectionTest(q, R, t, d)) d.epipolar_decides = !options_.reprojection_decides;
    if (d.motion_test == MotionTest::kNone && have_motion) {
      const Eigen::Vector3d b1 = q.xn_cur.homogeneous(), d0 = R * q.xn_prev.homogeneous();
      const double parallax = std::acos(std::clamp(b1.normalized().dot(d0.normalized()), -1.0, 1.0));
      if (f * parallax >= options_.min_cheirality_parallax_px) {
        // Z1 b1 - Z0 d0 = t, least squares in (Z1, Z0).
        Eigen::Matrix<double, 3, 2> A;
        A.col(0) = b1;
        A.col(1) = -d0;
        const Eigen::Vector2d z = A.colPivHouseholderQr().solve(t);
        d.motion_test = MotionTest::kCheirality;
        d.depth0_m = z.y();
        d.motion_failed = z.x() <= 0.0 || z.y() <= 0.0;
      }
    }
    classify(d);
  }
}

}  // namespace canyon::vision

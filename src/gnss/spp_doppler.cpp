// Doppler velocity and clock drift: a linear weighted least squares with chi-square FDE.
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <fmt/format.h>

#include "common/statistics.h"
#include "common/geodesy.h"
#include "gnss/ambiguity_resolution.h"
#include "gnss/atmosphere.h"
#include "gnss/spp_velocity.h"
#include "gnss/spp_wls.h"

namespace canyon::gnss {
namespace {

struct LinearFit {
  bool ok = false;
  Eigen::Vector4d x = Eigen::Vector4d::Zero();
  Eigen::Matrix4d cov = Eigen::Matrix4d::Zero();
  double sse = 0.0;
  int n = 0;
};

bool usable(const RangeRateMeasurement& m) {
  return std::isfinite(m.range_rate_mps) && std::isfinite(m.sat_clock_drift) &&
         m.variance > 0.0 && std::isfinite(m.variance) && m.sat_pos.allFinite() &&
         m.sat_vel.allFinite();
}

// Row h and the observation y with the receiver-velocity-free part moved to the left.
void rowOf(const RangeRateMeasurement& m, const Eigen::Vector3d& p, Eigen::Vector4d& h, double& y) {
  const Eigen::Vector3d u = (m.sat_pos - p).normalized();
  constexpr double w = kOmegaEarth / kSpeedOfLight;
  h << -u.x() - w * m.sat_pos.y(), -u.y() + w * m.sat_pos.x(), -u.z(), 1.0;
  y = m.range_rate_mps + kSpeedOfLight * m.sat_clock_drift -
      geometricRangeRate(m.sat_pos, m.sat_vel, p, Eigen::Vector3d::Zero());
}

LinearFit fit(const std::vector<RangeRateMeasurement>& meas, const std::vector<char>& active,
              const Eigen::Vector3d& p) {
  LinearFit f;
  Eigen::Matrix4d normal = Eigen::Matrix4d::Zero();
  Eigen::Vector4d rhs = Eigen::Vector4d::Zero();
  for (size_t i = 0; i < meas.size(); ++i) {
    if (!active[i]) continue;
    Eigen::Vector4d h;
    double y = 0;
    rowOf(meas[i], p, h, y);
    normal += h * h.transpose() / meas[i].variance;
    rhs += h * y / meas[i].variance;
    ++f.n;
  }
  if (f.n < 4) return f;
  Eigen::LDLT<Eigen::Matrix4d> ldlt(normal);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive() ||
      ldlt.vectorD().minCoeff() <= 1e-12 * ldlt.vectorD().maxCoeff())
    return f;
  f.x = ldlt.solve(rhs);
  f.cov = ldlt.solve(Eigen::Matrix4d::Identity());
  for (size_t i = 0; i < meas.size(); ++i) {
    if (!active[i]) continue;
    Eigen::Vector4d h;
    double y = 0;
    rowOf(meas[i], p, h, y);
    const double v = y - h.dot(f.x);
    f.sse += v * v / meas[i].variance;
  }
  f.ok = f.x.allFinite();
  return f;
}

}  // namespace

VelocityResult solveVelocity(const std::vector<RangeRateMeasurement>& meas,
                             const Eigen::Vector3d& rx_pos, const VelocityOptions& opt) {
  VelocityResult r;
  const size_t n = meas.size();
  r.residual_mps.assign(n, std::numeric_limits<double>::quiet_NaN());
  r.used.assign(n, false);
  std::vector<char> active(n, 0);
  int count = 0;
  for (size_t i = 0; i < n; ++i) {
    active[i] = usable(meas[i]) ? 1 : 0;
    count += active[i];
  }
  if (count < 4) {
    r.reason = fmt::format("too few Doppler measurements: {} for 4 unknowns", count);
    return r;
  }
  if (opt.fde) {
    SubsetFitFn fn = [&](const std::vector<char>& act) {
      const LinearFit f = fit(meas, act, rx_pos);
      return SubsetFitStats{f.ok, f.sse, f.n - 4};
    };
    active = faultDetectionExclusion(active, fn, opt.pfa, opt.max_exclusions).active;
  }
  const LinearFit f = fit(meas, active, rx_pos);
  if (!f.ok) {
    r.reason = "singular Doppler geometry";
    return r;
  }
  r.vel = f.x.head<3>();
  r.clock_drift_mps = f.x(3);
  r.cov = f.cov;
  r.num_used = f.n;
  r.dof = f.n - 4;
  r.chi2 = f.sse;
  r.consistent = r.dof >= 1 && f.sse <= chiSquareQuantile(1.0 - opt.pfa, r.dof);
  for (size_t i = 0; i < n; ++i) {
    if (!usable(meas[i])) continue;
    Eigen::Vector4d h;
    double y = 0;
    rowOf(meas[i], rx_pos, h, y);
    r.residual_mps[i] = y - h.dot(f.x);
    r.used[i] = active[i] != 0;
  }
  r.valid = true;
  return r;
}

}  // namespace canyon::gnss

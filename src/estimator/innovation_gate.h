#pragma once
// Innovation gate of the code against a predicted antenna position (rtk-ins: the IMU prediction).
//
// Per (system, band) group, the single-difference code innovation of satellite i at the
// predicted antenna position p (ECEF) is
//     e_i = SD_i - (rho_i(p) - rho_base,i)        (m; the troposphere is already removed)
// and carries the rover-minus-base clock, common to the group. With c = median_i e_i,
//     d_i = e_i - c,   var(d_i) ~ sigma_sd,i^2 + sigma_p^2,
// and a satellite is an outlier if |d_i| > gate * sqrt(var) on any of its bands. NLOS
// reception delays the code by its extra path (metres to tens of metres), which a prediction
// good to a metre shows at once; the window's own residual test, in contrast, sees the NLOS
// code only after it has pulled the solution. A group in which more than half the satellites
// fail is left alone: then the prediction, not the code, is the likelier culprit.
#include <functional>
#include <set>

#include <Eigen/Core>

#include "gnss/single_difference.h"

namespace canyon::estimator {

std::set<gnss::SatId> codeInnovationOutliers(const gnss::SdEpoch& sd, const Eigen::Vector3d& p_pred,
                                             const std::function<double(const gnss::SignalSd&)>& sigma_sd_m,
                                             double sigma_pred_m, double gate_sigma);

/// Doppler gate against a predicted antenna velocity v_pred (ECEF, m/s; rtk-ins: the IMU
/// prediction, lever-arm rate included). The range-rate innovation of satellite i,
///     e_i = -lambda D_i - u_i^T (v_s,i - v_pred) + c ddt_s,i        (m/s)
/// carries the receiver clock drift, common to every satellite of the receiver. With
/// c = median_i e_i, a satellite fails if |e_i - c| > gate * hypot(sigma_i, sigma_pred) (its first
/// band with a Doppler). A reflected path whose length changes as the vehicle moves, NLOS off a
/// wall the vehicle is not driving along, adds d(excess)/dt = 2 (v.n)(n.u) to its range rate: a
/// metre per second at 10 m/s, while 0.1 s of IMU adds only millimetres per second (bias x dt) to
/// the velocity error of the last state.
/// Fewer than four satellites, or more than half of them failing, give no outliers.
std::set<gnss::SatId> dopplerInnovationOutliers(const gnss::SdEpoch& sd, const Eigen::Vector3d& p_pred,
                                                const Eigen::Vector3d& v_pred,
                                                const std::function<double(const gnss::SignalSd&)>& sigma_mps,
                                                double sigma_pred_mps, double gate_sigma);

}  // namespace canyon::estimator

#include "sim/planar_path.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace canyon::sim {
namespace {

constexpr double kGlX[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290, -0.1834346424956498,
                            0.1834346424956498,  0.5255324099163290,  0.7966664774136267,  0.9602898564975363};
constexpr double kGlW[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873, 0.3626837833783620,
                            0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};

// Ramp and arc lengths of a turn by |angle| with radius R and nominal ramp length L.
void turnLengths(double angle, double radius, double transition, double& ramp, double& arc) {
  const double a = std::abs(angle);
  if (a * radius >= transition) {
    ramp = transition;
    arc = a * radius - transition;
  } else {
    ramp = a * radius;
    arc = 0.0;
  }
}

}  // namespace

double PlanarPath::headingAt(const Piece& pc, double u) {
  const double x = pc.len > 0 ? u / pc.len : 0.0;
  switch (pc.kind) {
    case Kind::Line: return pc.theta0;
    case Kind::Arc: return pc.theta0 + pc.kappa * u;
    case Kind::RampIn: return pc.theta0 + pc.kappa * pc.len * (x * x * x - 0.5 * x * x * x * x);
    case Kind::RampOut: return pc.theta0 + pc.kappa * (u - pc.len * (x * x * x - 0.5 * x * x * x * x));
  }
  return pc.theta0;
}

double PlanarPath::kappaAt(const Piece& pc, double u, double* dkappa) {
  const double x = pc.len > 0 ? u / pc.len : 0.0;
  double k = 0.0, dk = 0.0;
  switch (pc.kind) {
    case Kind::Line: break;
    case Kind::Arc: k = pc.kappa; break;
    case Kind::RampIn:
      k = pc.kappa * (3 * x * x - 2 * x * x * x);
      dk = pc.kappa * (6 * x - 6 * x * x) / pc.len;
      break;
    case Kind::RampOut:
      k = pc.kappa * (1 - 3 * x * x + 2 * x * x * x);
      dk = -pc.kappa * (6 * x - 6 * x * x) / pc.len;
      break;
  }
  if (dkappa) *dkappa = dk;
  return k;
}

Eigen::Vector2d PlanarPath::integrate(const Piece& pc, double u0, double u1) {
  const double m = 0.5 * (u0 + u1), h = 0.5 * (u1 - u0);
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (int i = 0; i < 8; ++i) {
    const double th = headingAt(pc, m + h * kGlX[i]);
    sum += kGlW[i] * Eigen::Vector2d(std::cos(th), std::sin(th));
  }
  return h * sum;
}

Eigen::Vector2d PlanarPath::positionAt(const Piece& pc, double u) {
  switch (pc.kind) {
    case Kind::Line: return pc.p0 + u * Eigen::Vector2d(std::cos(pc.theta0), std::sin(pc.theta0));
    case Kind::Arc: {
      const double th = headingAt(pc, u);
      return pc.p0 + Eigen::Vector2d(std::sin(th) - std::sin(pc.theta0), std::cos(pc.theta0) - std::cos(th)) / pc.kappa;
    }
    default: {
      const auto k = std::min(static_cast<std::size_t>(u / kNodeStep), pc.nodes.size() - 1);
      const double uk = static_cast<double>(k) * kNodeStep;
      return pc.nodes[k] + integrate(pc, uk, u);
    }
  }
}

void PlanarPath::addPiece(Kind kind, double len, double kappa, const Eigen::Vector2d& p0, double theta0) {
  if (len <= 0.0) return;
  Piece pc;
  pc.kind = kind, pc.s0 = length_, pc.len = len, pc.p0 = p0, pc.theta0 = theta0, pc.kappa = kappa;
  if (kind == Kind::RampIn || kind == Kind::RampOut) {
    pc.nodes.push_back(p0);
    for (double u = kNodeStep; u <= len; u += kNodeStep)
      pc.nodes.push_back(pc.nodes.back() + integrate(pc, u - kNodeStep, u));
  }
  pieces_.push_back(std::move(pc));
  length_ += len;
}

double PlanarPath::tangentLength(double angle, double radius, double transition) {
  if (std::abs(angle) < 1e-9) return 0.0;
  PlanarPath turn;
  double ramp, arc;
  turnLengths(angle, radius, transition, ramp, arc);
  const double kappa = angle > 0 ? 1.0 / radius : -1.0 / radius;
  auto end = [&]() {
    const Piece& last = turn.pieces_.back();
    return std::pair(positionAt(last, last.len), headingAt(last, last.len));
  };
  turn.addPiece(Kind::RampIn, ramp, kappa, Eigen::Vector2d::Zero(), 0.0);
  auto [p1, t1] = end();
  turn.addPiece(Kind::Arc, arc, kappa, p1, t1);
  auto [p2, t2] = end();
  turn.addPiece(Kind::RampOut, ramp, kappa, p2, t2);
  const Eigen::Vector2d pe = end().first;
  // Corner: where the incoming line (the x axis) meets the outgoing line through pe.
  return pe.x() - pe.y() * std::cos(angle) / std::sin(angle);
}

PlanarPath::PlanarPath(const std::vector<Eigen::Vector2d>& c, double radius, double transition) {
  if (c.size() < 2) throw std::invalid_argument("trajectory: needs at least two waypoints");
  if (radius <= 0.0 || transition <= 0.0) throw std::invalid_argument("trajectory: turn radius and transition must be > 0");
  const std::size_t n = c.size() - 1;
  std::vector<Eigen::Vector2d> d(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector2d seg = c[k + 1] - c[k];
    if (seg.norm() < 1e-6) throw std::invalid_argument("trajectory: waypoints " + std::to_string(k) + " and " +
                                                       std::to_string(k + 1) + " coincide");
    d[k] = seg.normalized();
  }
  std::vector<double> angle(n + 1, 0.0), tan_len(n + 1, 0.0);
  for (std::size_t k = 1; k < n; ++k) {
    angle[k] = std::atan2(d[k - 1].x() * d[k].y() - d[k - 1].y() * d[k].x(), d[k - 1].dot(d[k]));
    if (std::abs(angle[k]) > 170.0 * 3.14159265358979323846 / 180.0)
      throw std::invalid_argument("trajectory: U-turn at waypoint " + std::to_string(k));
    tan_len[k] = tangentLength(angle[k], radius, transition);
  }
  corner_s_.assign(n + 1, 0.0);
  Eigen::Vector2d p = c[0];
  double theta = std::atan2(d[0].y(), d[0].x());
  for (std::size_t k = 0; k < n; ++k) {
    const double avail = (c[k + 1] - c[k]).norm() - tan_len[k] - tan_len[k + 1];
    if (avail < -1e-9)
      throw std::invalid_argument("trajectory: waypoints " + std::to_string(k) + " and " + std::to_string(k + 1) +
                                  " are too close for the turns");
    addPiece(Kind::Line, std::max(0.0, avail), 0.0, p, theta);
    if (!pieces_.empty()) p = positionAt(pieces_.back(), pieces_.back().len), theta = headingAt(pieces_.back(), pieces_.back().len);
    corner_s_[k + 1] = length_;
    if (k + 1 == n || std::abs(angle[k + 1]) < 1e-9) continue;
    double ramp, arc;
    turnLengths(angle[k + 1], radius, transition, ramp, arc);
    const double kappa = angle[k + 1] > 0 ? 1.0 / radius : -1.0 / radius;
    PathTurn turn;
    turn.s0 = length_, turn.kappa_max = 1.0 / radius, turn.corner = static_cast<int>(k + 1);
    for (Kind kind : {Kind::RampIn, Kind::Arc, Kind::RampOut}) {
      addPiece(kind, kind == Kind::Arc ? arc : ramp, kappa, p, theta);
      p = positionAt(pieces_.back(), pieces_.back().len);
      theta = headingAt(pieces_.back(), pieces_.back().len);
    }
    turn.s1 = length_;
    turns_.push_back(turn);
  }
  if (pieces_.empty()) throw std::invalid_argument("trajectory: the path has zero length");
}

PathPoint PlanarPath::at(double s) const {
  s = std::clamp(s, 0.0, length_);
  auto it = std::upper_bound(pieces_.begin(), pieces_.end(), s, [](double v, const Piece& pc) { return v < pc.s0; });
  const Piece& pc = *(it == pieces_.begin() ? it : it - 1);
  const double u = std::clamp(s - pc.s0, 0.0, pc.len);
  PathPoint pt;
  pt.p = positionAt(pc, u);
  pt.heading = headingAt(pc, u);
  pt.kappa = kappaAt(pc, u, &pt.dkappa);
  return pt;
}

}  // namespace canyon::sim

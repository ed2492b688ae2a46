#pragma once
// A smooth planar path through the corners of a polyline, parameterised by arc length s (m).
//
// Each corner is replaced by a symmetric turn: a curvature ramp kappa(s) = kappa_m S(s/L_r) with
// S(x) = 3x^2 - 2x^3, a circular arc of curvature kappa_m = 1/R, and the mirrored ramp down.
// Curvature and its derivative are therefore continuous (C1), so along the path the heading is
// C2 and the position C3; with a C2 speed profile the vehicle acceleration a = s'' T + s'^2 kappa N
// and the yaw rate kappa s' are continuous, which is what an IMU needs. If the turn angle is too
// small for two full ramps, the ramps shorten and the arc vanishes.
//
// Heading is analytic on every piece; the position on a ramp is the integral of
// (cos theta, sin theta), evaluated by 8-point Gauss-Legendre from a table of nodes every 0.5 m
// (error far below 1e-9 m). U-turns (|turn| > 170 deg) are not supported.
#include <vector>

#include <Eigen/Core>

namespace canyon::sim {

struct PathPoint {
  Eigen::Vector2d p = Eigen::Vector2d::Zero();  ///< m, world frame
  double heading = 0.0;  ///< rad, direction of travel from east, counter-clockwise
  double kappa = 0.0;    ///< 1/m, signed curvature (positive: turning left)
  double dkappa = 0.0;   ///< 1/m^2, d kappa / d s
};

/// A turn's extent along the path.
struct PathTurn {
  double s0 = 0.0, s1 = 0.0;  ///< m
  double kappa_max = 0.0;     ///< 1/m, magnitude
  int corner = 0;             ///< index of the polyline corner
};

class PlanarPath {
 public:
  PlanarPath() = default;
  /// Throws std::invalid_argument when corners are too close for the turns, or a U-turn.
  PlanarPath(const std::vector<Eigen::Vector2d>& corners, double radius_m, double transition_m);

  double length() const { return length_; }
  PathPoint at(double s) const;
  const std::vector<PathTurn>& turns() const { return turns_; }
  /// Arc length where the path passes corner i (turn entry for a turning corner).
  double cornerS(std::size_t i) const { return corner_s_[i]; }

  /// Distance from the turn entry to the corner (and from the corner to the turn exit) of a turn
  /// by `angle` rad.
  static double tangentLength(double angle, double radius_m, double transition_m);

 private:
  enum class Kind { Line, RampIn, Arc, RampOut };
  struct Piece {
    Kind kind = Kind::Line;
    double s0 = 0.0, len = 0.0;
    Eigen::Vector2d p0 = Eigen::Vector2d::Zero();
    double theta0 = 0.0;
    double kappa = 0.0;          // signed peak curvature (0 for lines)
    std::vector<Eigen::Vector2d> nodes;  // ramps: position every kNodeStep from p0
  };
  static constexpr double kNodeStep = 0.5;

  static double headingAt(const Piece& pc, double u);
  static double kappaAt(const Piece& pc, double u, double* dkappa);
  static Eigen::Vector2d integrate(const Piece& pc, double u0, double u1);
  static Eigen::Vector2d positionAt(const Piece& pc, double u);
  void addPiece(Kind kind, double len, double kappa, const Eigen::Vector2d& p0, double theta0);

  std::vector<Piece> pieces_;
  std::vector<PathTurn> turns_;
  std::vector<double> corner_s_;
  double length_ = 0.0;
};

}  // namespace canyon::sim

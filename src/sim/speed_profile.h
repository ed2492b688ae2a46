#pragma once
// Along-track motion s(t) of the vehicle: standing, cruising and quintic speed transitions.
//
// A transition from v0 to v1 over T seconds follows v(tau) = v0 + (v1 - v0) S(tau / T) with
// S(x) = 10x^3 - 15x^4 + 6x^5, so acceleration and jerk are zero at both ends and the motion is
// C3 in time. Its peak acceleration is 1.875 |v1 - v0| / T; T is chosen so it equals the
// configured maximum, but never shorter than kMinTransition_s (small speed changes would
// otherwise have large jerk).
//
// Constraints are zones along s: stops (a point with a standing time) and speed limits over an
// interval (turns, driven at constant speed). Between zones the vehicle accelerates to the
// highest speed the gap allows (at most the cruise speed) and slows for the next zone; a
// forward and a backward pass first lower zone speeds that cannot be reached.
#include <limits>
#include <vector>

namespace canyon::sim {

struct SpeedZone {
  double s0 = 0.0, s1 = 0.0;  ///< m; s0 == s1 for a stop
  double v = 0.0;             ///< m/s, speed through the zone (0: stop)
  double dwell_s = 0.0;       ///< s standing (stops)
};

struct AlongTrack {
  double s = 0.0;  ///< m
  double v = 0.0;  ///< m/s
  double a = 0.0;  ///< m/s^2
  double j = 0.0;  ///< m/s^3
};

class SpeedProfile {
 public:
  static constexpr double kMinTransition_s = 2.0;

  SpeedProfile() = default;
  /// Zones sorted by s and not overlapping; the path ends at `length` (where the vehicle stops
  /// for good). Throws std::invalid_argument when a zone cannot be driven at > 0.3 m/s.
  SpeedProfile(std::vector<SpeedZone> zones, double length, double cruise_mps, double max_accel_mps2);

  AlongTrack at(double t) const;
  /// Time of arriving at the end of the path, s.
  double arrivalTime() const { return arrival_s_; }

  /// Duration and distance of a transition between two speeds.
  double transitionTime(double v0, double v1) const;
  double transitionDistance(double v0, double v1) const { return 0.5 * (v0 + v1) * transitionTime(v0, v1); }

 private:
  struct Piece {
    double t0 = 0.0, dur = 0.0, s0 = 0.0, v0 = 0.0, dv = 0.0;  // dv != 0: a transition
  };
  void addConst(double v, double dur);
  void addTransition(double v0, double v1);
  /// Highest v1 reachable from v0 within distance d.
  double reach(double v0, double d) const;

  std::vector<Piece> pieces_;
  double accel_ = 1.0;
  double t_ = 0.0, s_ = 0.0;  // end of the pieces so far
  double arrival_s_ = 0.0;
};

}  // namespace canyon::sim

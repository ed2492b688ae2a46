#pragma once
// Internal to the solution module: one factory per output format, and the numeric conventions
// the writers and readers share.
#include <cmath>
#include <iosfwd>
#include <memory>

#include "solution/writers.h"

namespace canyon::detail {

std::unique_ptr<SolutionWriter> makePosWriter(std::ostream& out, const SolutionInfo& info);
std::unique_ptr<SolutionWriter> makeCsvWriter(std::ostream& out, const SolutionInfo& info);
std::unique_ptr<SolutionWriter> makeNmeaWriter(std::ostream& out, const SolutionInfo& info);
std::unique_ptr<SolutionWriter> makeTumWriter(std::ostream& out, const SolutionInfo& info);

/// RTKLIB's convention for a covariance term in a standard-deviation column: sign(c) sqrt(|c|).
/// NaN maps to 0 so that a column never holds text a reader cannot parse.
inline double signedSqrt(double c) {
  if (!(c == c)) return 0.0;
  return c < 0.0 ? -std::sqrt(-c) : std::sqrt(c);
}
/// Inverse of signedSqrt: sign(s) s^2.
inline double signedSquare(double s) { return s < 0.0 ? -s * s : s * s; }
/// A variance printed as a standard deviation; negative or NaN variances print as 0 (as RTKLIB).
inline double stdFromVar(double v) { return v > 0.0 ? std::sqrt(v) : 0.0; }

}  // namespace canyon::detail

#pragma once
// The C/N0 a line-of-sight signal of one system and band reaches at a given elevation, learned
// from the receiver's own data, and how far a signal falls below it.
//
// Model: cn0_los(el) = z - k (1 - sin el)^2. The shape is the antenna gain roll-off toward the
// horizon. A least-squares fit to the Septentrio open-sky data in shared/data (L1, RTKLIB
// residual output) gives k = 16.3 (GPS), 14.2 (GLONASS) and 15.8 (BeiDou) dB, with 90 % of the
// residuals within +-4 dB; k = 15 is the default. z, the zenith value, depends on the system, the
// band, the receiver and the antenna, so it is learned: each observation adds cn0 + k (1 - sin el)^2
// to a histogram of its (system, band), and z is that histogram's `quantile`. A high quantile is
// robust to NLOS signals, which only ever pull the histogram down (a reflection loses power): with
// half of the signals NLOS, the 0.75 quantile still lands near the median of the LOS ones.
//
// The deficit z - k (1 - sin el)^2 - cn0 (dB) is what the stochastic model turns into a weight.
#include <array>
#include <cstdint>
#include <map>
#include <utility>

#include "gnss/satellite_id.h"

namespace canyon::gnss {

struct Cn0TemplateOptions {
  double rolloff_db = 15.0;  ///< k: the loss from zenith to the horizon, dB
  double quantile = 0.75;    ///< of the zenith-normalised C/N0 histogram
  int min_samples = 20;      ///< before this many, the deficit is unknown (NaN)
};

class Cn0Template {
 public:
  explicit Cn0Template(Cn0TemplateOptions opt = {}) : opt_(opt) {}

  /// Adds one signal's C/N0 (dB-Hz) at elevation `el_rad`; non-finite or non-positive values are ignored.
  void observe(System sys, char band, double el_rad, double cn0_dbhz);
  /// The learned LOS C/N0 at this elevation, dB-Hz; NaN until `min_samples` were observed.
  double expected(System sys, char band, double el_rad) const;
  /// expected - cn0, dB (positive: weaker than a LOS signal); NaN when either is unknown.
  double deficit(System sys, char band, double el_rad, double cn0_dbhz) const;

 private:
  static constexpr double kBinDb = 0.25;
  static constexpr int kBins = 400;  // 0 to 100 dB-Hz
  struct Histogram {
    std::array<std::int64_t, kBins> count{};
    std::int64_t total = 0;
    mutable double zenith = 0.0;  // cached quantile
    mutable bool fresh = false;
  };
  double rolloff(double el_rad) const;
  double zenith(const Histogram& h) const;
  Cn0TemplateOptions opt_;
  std::map<std::pair<System, char>, Histogram> hist_;
};

}  // namespace canyon::gnss

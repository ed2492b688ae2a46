#include "gnss/cn0_template.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace canyon::gnss {

double Cn0Template::rolloff(double el_rad) const {
  const double x = 1.0 - std::sin(std::clamp(el_rad, 0.0, std::numbers::pi / 2.0));
  return opt_.rolloff_db * x * x;
}

void Cn0Template::observe(System sys, char band, double el_rad, double cn0_dbhz) {
  if (!std::isfinite(cn0_dbhz) || cn0_dbhz <= 0.0 || !std::isfinite(el_rad)) return;
  const double z = cn0_dbhz + rolloff(el_rad);
  const int bin = std::clamp(static_cast<int>(z / kBinDb), 0, kBins - 1);
  Histogram& h = hist_[{sys, band}];
  ++h.count[static_cast<std::size_t>(bin)];
  ++h.total;
  h.fresh = false;
}

double Cn0Template::zenith(const Histogram& h) const {
  if (h.fresh) return h.zenith;
  const auto target = static_cast<std::int64_t>(std::ceil(opt_.quantile * static_cast<double>(h.total)));
  std::int64_t seen = 0;
  int bin = 0;
  for (; bin < kBins; ++bin) {
    seen += h.count[static_cast<std::size_t>(bin)];
    if (seen >= std::max<std::int64_t>(target, 1)) break;
  }
  h.zenith = (std::min(bin, kBins - 1) + 0.5) * kBinDb;
  h.fresh = true;
  return h.zenith;
}

double Cn0Template::expected(System sys, char band, double el_rad) const {
  const auto it = hist_.find({sys, band});
  if (it == hist_.end() || it->second.total < opt_.min_samples || !std::isfinite(el_rad))
    return std::numeric_limits<double>::quiet_NaN();
  return zenith(it->second) - rolloff(el_rad);
}

double Cn0Template::deficit(System sys, char band, double el_rad, double cn0_dbhz) const {
  if (!std::isfinite(cn0_dbhz) || cn0_dbhz <= 0.0) return std::numeric_limits<double>::quiet_NaN();
  return expected(sys, band, el_rad) - cn0_dbhz;
}

}  // namespace canyon::gnss

#include "imu/imu_sample.h"

#include <algorithm>

namespace canyon::imu {

ImuSample interpolate(const ImuSample& a, const ImuSample& b, int64_t t_ns) {
  if (b.stamp_ns == a.stamp_ns) return a;
  const double u = static_cast<double>(t_ns - a.stamp_ns) / static_cast<double>(b.stamp_ns - a.stamp_ns);
  return {t_ns, (1.0 - u) * a.gyro_b + u * b.gyro_b, (1.0 - u) * a.accel_b + u * b.accel_b};
}

ImuSamples sliceImu(const ImuSamples& samples, int64_t t0_ns, int64_t t1_ns) {
  if (samples.size() < 2 || t1_ns <= t0_ns || samples.front().stamp_ns > t0_ns || samples.back().stamp_ns < t1_ns)
    return {};
  auto byStamp = [](const ImuSample& s, int64_t t) { return s.stamp_ns < t; };
  // First sample at or after t0, first sample at or after t1.
  auto lo = std::lower_bound(samples.begin(), samples.end(), t0_ns, byStamp);
  auto hi = std::lower_bound(lo, samples.end(), t1_ns, byStamp);
  ImuSamples out;
  out.push_back(lo->stamp_ns == t0_ns ? *lo : interpolate(*(lo - 1), *lo, t0_ns));
  for (auto it = lo; it != hi; ++it)
    if (it->stamp_ns > t0_ns) out.push_back(*it);
  out.push_back(hi->stamp_ns == t1_ns ? *hi : interpolate(*(hi - 1), *hi, t1_ns));
  return out;
}

}  // namespace canyon::imu

#pragma once
// Reads IMU CSV logs (EuRoC layout or any layout an ImuCsvFormat describes) and checks the
// sample timing. Damage is reported through common/diagnostics.h:
//  - warnings (file, line, reason), the sample is dropped and reading goes on:
//      malformed line (wrong field count, not a number, non-finite value), a truncated last
//      line, a duplicated stamp (equal to the previous kept one), a non-monotonic stamp (earlier
//      than the previous kept one);
//  - warnings, the sample is kept: a gap, i.e. an interval > gap_factor x nominal period;
//  - InputError (exit 3): the file cannot be opened, is empty or binary, lacks a named column in
//    its header, holds no valid sample, or more than max_bad_fraction of its lines are malformed.
// The nominal period is 1 / nominal_rate_hz, or the median of the positive intervals.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "common/diagnostics.h"
#include "imu/imu_csv_format.h"
#include "imu/imu_sample.h"

namespace canyon::imu {

struct ImuGap {
  std::size_t line = 0;       ///< line of the sample after the gap
  int64_t start_ns = 0;       ///< stamp before the gap
  double length_s = 0.0;      ///< interval across the gap
};

struct ImuTimingReport {
  double nominal_period_s = 0.0;   ///< s
  double rate_hz = 0.0;            ///< 1 / nominal period
  double span_s = 0.0;             ///< last - first stamp, s
  std::size_t lines = 0;           ///< data lines seen (comments and header excluded)
  std::size_t malformed = 0;
  std::size_t duplicates = 0;
  std::size_t non_monotonic = 0;
  std::vector<ImuGap> gaps;
  std::size_t missing_samples = 0;  ///< estimated from the gaps: round(length / period) - 1 each
};

struct ImuLog {
  ImuSamples samples;
  ImuTimingReport timing;
};

/// Throws InputError for an unusable file and UsageError for an inconsistent format.
ImuLog readImuCsv(const std::string& path, const ImuCsvFormat& format, Diagnostics& diag);
/// The same on text in memory; `name` is the file name used in messages.
ImuLog parseImuCsv(std::string_view text, const std::string& name, const ImuCsvFormat& format, Diagnostics& diag);

}  // namespace canyon::imu

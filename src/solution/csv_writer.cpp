// canyon's .csv output: one row per epoch with every SolutionEpoch field, columns named in
// kSolutionCsvHeader. Time is given three ways (week, tow, ns); readers use the exact ns.
#include <ostream>

#include <fmt/format.h>

#include "common/geodesy.h"
#include "solution/writer_impl.h"

namespace canyon::detail {
namespace {

class CsvWriter : public SolutionWriter {
 public:
  explicit CsvWriter(std::ostream& out) : out_(out) { out_ << kSolutionCsvHeader << '\n'; }

  void write(const SolutionEpoch& e) override {
    const Geodetic g = ecefToGeodetic(e.pos);
    const Eigen::Matrix3d c = covEcefToEnu(e.pos_cov, g.lat, g.lon);
    std::string row = fmt::format("{},{:.6f},{},{:.4f},{:.4f},{:.4f},{:.9f},{:.9f},{:.4f},", e.time.week(),
                                  e.time.tow(), e.time.ns, e.pos.x(), e.pos.y(), e.pos.z(), g.lat / kDeg,
                                  g.lon / kDeg, g.h);
    row += e.has_velocity ? fmt::format("{:.4f},{:.4f},{:.4f},", e.vel.x(), e.vel.y(), e.vel.z()) : ",,,";
    row += fmt::format("{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},", stdFromVar(c(0, 0)), stdFromVar(c(1, 1)),
                       stdFromVar(c(2, 2)), signedSqrt(c(0, 1)), signedSqrt(c(0, 2)), signedSqrt(c(1, 2)));
    row += fmt::format("{},{},{:.2f},{},{:.2f},{:.2f},{:.4f},", static_cast<int>(e.quality), e.num_sats, e.ratio,
                       e.num_fixed, e.age_s, e.gdop, e.clock_drift_mps);
    if (e.has_attitude) {
      const Eigen::Quaterniond& q = e.q_enu_body;
      row += fmt::format("{:.9f},{:.9f},{:.9f},{:.9f}", q.w(), q.x(), q.y(), q.z());
    } else {
      row += ",,,";
    }
    out_ << row << '\n';
  }

  void finish() override { out_.flush(); }

 private:
  std::ostream& out_;
};

}  // namespace

std::unique_ptr<SolutionWriter> makeCsvWriter(std::ostream& out, const SolutionInfo&) {
  return std::make_unique<CsvWriter>(out);
}

}  // namespace canyon::detail

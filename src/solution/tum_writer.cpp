// TUM trajectory format ("t x y z qx qy qz qw", one pose per line), as the TUM RGB-D benchmark
// tools and evo read it. Positions are ENU at the first written epoch, so that the numbers stay
// small and a plot of x/y is a map.
#include <cstdint>
#include <cstdlib>
#include <ostream>

#include <fmt/format.h>

#include "common/geodesy.h"
#include "solution/writer_impl.h"

namespace canyon::detail {
namespace {

class TumWriter : public SolutionWriter {
 public:
  explicit TumWriter(std::ostream& out) : out_(out) {}

  void write(const SolutionEpoch& e) override {
    if (e.quality == Quality::None || !e.pos.allFinite()) return;  // no pose to give
    if (!origin_set_) {
      origin_ = e.pos;
      const Geodetic g = ecefToGeodetic(origin_);
      r_enu_ecef_ = rotEcefToEnu(g.lat, g.lon);
      origin_set_ = true;
    }
    const Eigen::Vector3d p = r_enu_ecef_ * (e.pos - origin_);
    const Eigen::Quaterniond q = e.has_attitude ? e.q_enu_body.normalized() : Eigen::Quaterniond::Identity();
    // Seconds from the integer nanoseconds: a double of ~1.4e9 s has only microseconds to spare.
    const int64_t us = (e.time.ns >= 0 ? e.time.ns + 500 : e.time.ns - 500) / 1000;
    out_ << fmt::format("{}.{:06d} {:.4f} {:.4f} {:.4f} {:.7f} {:.7f} {:.7f} {:.7f}\n", us / 1'000'000,
                        std::abs(us % 1'000'000), p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w());
  }

  void finish() override { out_.flush(); }

 private:
  std::ostream& out_;
  bool origin_set_ = false;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d r_enu_ecef_ = Eigen::Matrix3d::Identity();
};

}  // namespace

std::unique_ptr<SolutionWriter> makeTumWriter(std::ostream& out, const SolutionInfo&) {
  return std::make_unique<TumWriter>(out);
}

}  // namespace canyon::detail

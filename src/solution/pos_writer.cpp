// RTKLIB .pos writer. Column widths follow RTKLIB 2.4.3's outpos()/outsolheads() with the
// default options (lat/lon in degrees, GPST yyyy/mm/dd, 3 decimals of seconds, ' ' separator), so
// that our file is indistinguishable from rnx2rtkp output to pos2kml and rtkplot.
#include <ostream>

#include <fmt/format.h>

#include "common/geodesy.h"
#include "solution/writer_impl.h"

namespace canyon::detail {
namespace {

class PosWriter : public SolutionWriter {
 public:
  PosWriter(std::ostream& out, const SolutionInfo& info) : out_(out) { writeHeader(info); }

  void write(const SolutionEpoch& e) override {
    const Geodetic g = ecefToGeodetic(e.pos);
    const Eigen::Matrix3d c = covEcefToEnu(e.pos_cov, g.lat, g.lon);  // rows/cols E, N, U
    out_ << fmt::format(
        "{} {:14.9f} {:14.9f} {:10.4f} {:3d} {:3d} {:8.4f} {:8.4f} {:8.4f} {:8.4f} {:8.4f} {:8.4f} {:6.2f} {:6.1f}\n",
        e.time.toString(3), g.lat / kDeg, g.lon / kDeg, g.h, static_cast<int>(e.quality), e.num_sats,
        stdFromVar(c(1, 1)), stdFromVar(c(0, 0)), stdFromVar(c(2, 2)), signedSqrt(c(0, 1)),
        signedSqrt(c(0, 2)), signedSqrt(c(1, 2)), e.age_s, e.ratio);
  }

  void finish() override { out_.flush(); }

 private:
  void writeHeader(const SolutionInfo& info) {
    out_ << fmt::format("% program   : {}\n", info.program);
    for (const auto& in : info.inputs) out_ << fmt::format("% inp file  : {}\n", in);
    if (!info.mode.empty()) out_ << fmt::format("% pos mode  : {}\n", info.mode);
    out_ << fmt::format("% elev mask : {:.1f} deg\n", info.elevation_mask_deg);
    if (!info.systems.empty()) out_ << fmt::format("% navi sys  : {}\n", info.systems);
    out_ << "%\n"
         << "% (lat/lon/height=WGS84/ellipsoidal,Q=1:fix,2:float,3:sbas,4:dgps,5:single,6:ppp,"
            "ns=# of satellites)\n"
         // RTKLIB pads the time label to the width of the time column (23) less the "%  " prefix.
         << fmt::format("%  {:<20} {:>14} {:>14} {:>10} {:>3} {:>3} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>6} {:>6}\n",
                        "GPST", "latitude(deg)", "longitude(deg)", "height(m)", "Q", "ns", "sdn(m)", "sde(m)",
                        "sdu(m)", "sdne(m)", "sdeu(m)", "sdun(m)", "age(s)", "ratio");
  }

  std::ostream& out_;
};

}  // namespace

std::unique_ptr<SolutionWriter> makePosWriter(std::ostream& out, const SolutionInfo& info) {
  return std::make_unique<PosWriter>(out, info);
}

}  // namespace canyon::detail

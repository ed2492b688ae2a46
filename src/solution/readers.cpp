// Format detection and the public entry points of readers.h. Detection looks only at the first
// non-blank line, so that a damaged row later in a file is a warning, not a different format.
#include "solution/readers.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "common/geodesy.h"
#include "solution/reader_impl.h"

namespace canyon {
namespace {

using detail::TextLine;

std::string lower(std::string_view s) {
  std::string o(s);
  std::transform(o.begin(), o.end(), o.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return o;
}

bool allNumbers(const std::vector<std::string_view>& t, std::size_t n) {
  if (t.size() < n) return false;
  for (std::size_t i = 0; i < n; ++i)
    if (!detail::parseDouble(t[i])) return false;
  return true;
}

TrajectoryFormat detect(const TextLine& first, const std::string& name) {
  const std::string_view s = detail::trim(first.text);
  if (detail::looksBinary(s)) throw InputError(name, first.number, "binary data, not a text trajectory file");
  if (s.front() == '%') return TrajectoryFormat::RtklibPos;
  const std::string l = lower(s.substr(0, 64));
  if (l.starts_with("#timestamp") || l.starts_with("timestamp")) return TrajectoryFormat::TruthCsv;
  if (l.starts_with("gps_week,")) return TrajectoryFormat::CanyonCsv;
  const auto tok = detail::splitTokens(s);
  if (tok.size() >= 2 && tok[0].find('/') != std::string_view::npos && tok[1].find(':') != std::string_view::npos)
    return TrajectoryFormat::RtklibPos;  // .pos rows without a header
  const auto fields = detail::splitFields(s, ',');
  if (fields.size() >= 5 && (allNumbers(fields, 2) || l.starts_with("week"))) return TrajectoryFormat::WeekTowCsv;
  if (fields.size() == 1 && allNumbers(tok, 5)) return TrajectoryFormat::RtklibPos;  // "week tow lat lon h ..."
  throw InputError(name, first.number,
                   "unrecognised trajectory format: expected an RTKLIB .pos file, a truth.csv header ('" +
                       std::string(kTruthCsvHeader) + "'), a canyon .csv header or week,tow,lat,lon,h rows");
}

}  // namespace

const char* trajectoryFormatName(TrajectoryFormat f) {
  switch (f) {
    case TrajectoryFormat::RtklibPos: return "RTKLIB .pos";
    case TrajectoryFormat::TruthCsv: return "dataset truth.csv";
    case TrajectoryFormat::WeekTowCsv: return "week,tow,lat,lon,h CSV";
    case TrajectoryFormat::CanyonCsv: return "canyon .csv";
  }
  return "unknown";
}

Trajectory readTrajectoryFile(std::istream& in, const std::string& name, Diagnostics& diag) {
  const std::vector<TextLine> lines = detail::readLines(in);
  const auto first = std::find_if(lines.begin(), lines.end(),
                                  [](const TextLine& l) { return !detail::trim(l.text).empty(); });
  if (first == lines.end()) throw InputError(name, 0, "empty file");
  Trajectory t;
  t.format = detect(*first, name);
  switch (t.format) {
    case TrajectoryFormat::RtklibPos: t.epochs = detail::readRtklibPos(lines, name, diag); break;
    case TrajectoryFormat::TruthCsv:
    case TrajectoryFormat::CanyonCsv: t.epochs = detail::readNamedCsv(lines, t.format, name, diag); break;
    case TrajectoryFormat::WeekTowCsv: t.epochs = detail::readWeekTowCsv(lines, name, diag); break;
  }
  return t;
}

Trajectory readTrajectoryFile(const std::string& path, Diagnostics& diag) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, 0, "is a directory, not a trajectory file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, fmt::format("cannot open: {}", std::strerror(errno)));
  return readTrajectoryFile(in, path, diag);
}

std::vector<SolutionEpoch> readTrajectory(std::istream& in, const std::string& name, Diagnostics& diag) {
  return readTrajectoryFile(in, name, diag).epochs;
}

std::vector<SolutionEpoch> readTrajectory(const std::string& path, Diagnostics& diag) {
  return readTrajectoryFile(path, diag).epochs;
}

std::string truthCsvRow(const SolutionEpoch& e) {
  const Geodetic g = ecefToGeodetic(e.pos);
  const Eigen::Quaterniond& q = e.q_enu_body;
  return fmt::format("{},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.9f},{:.9f},{:.9f},{:.9f},{:.10f},{:.10f},{:.4f}",
                     e.time.ns, e.pos.x(), e.pos.y(), e.pos.z(), e.vel.x(), e.vel.y(), e.vel.z(), q.w(), q.x(),
                     q.y(), q.z(), g.lat / kDeg, g.lon / kDeg, g.h);
}

}  // namespace canyon

#include "apps/canyon/summary.h"

#include <fmt/format.h>
#include <fstream>
#include <map>
#include <stdexcept>

#include "common/json_writer.h"
#include "solution/solution.h"

namespace canyon::app {
namespace {
double pct(std::size_t a, std::size_t b) { return b ? 100.0 * static_cast<double>(a) / static_cast<double>(b) : 0.0; }
}  // namespace

std::string summaryLine(const std::string& command, const std::string& mode, const pipeline::RunStats& st) {
  const std::string restarts = st.window_restarts ? fmt::format(", {} window restarts", st.window_restarts) : "";
  return fmt::format("canyon {} --mode {}: {} epochs, {} solutions ({:.1f}%), fix rate {:.1f}%, "
                     "{} rejected observations{}, {} warnings, {:.2f} s",
                     command, mode, st.epochs, st.solutions, pct(st.solutions, st.epochs),
                     100.0 * st.fixRate(), st.rejected_obs, restarts, st.warnings, st.seconds);
}

void writeSummaryJson(const std::string& path, const pipeline::SolveConfig& cfg, const config::Registry& reg,
                      const pipeline::RunStats& st) {
  JsonWriter j;
  j.beginObject();
  j.value("program", "canyon 0.1.0").value("mode", cfg.mode);
  j.beginObject("inputs").value("rover", cfg.input.rover).value("base", cfg.input.base);
  j.beginArray("nav");
  for (const auto& n : cfg.input.nav) j.element(n);
  j.endArray().value("imu", cfg.input.imu).value("camera", cfg.input.camera).endObject();
  j.beginObject("settings");
  for (const auto& e : reg.entries()) j.value(e.key, e.get());
  j.endObject();
  j.value("epochs", st.epochs).value("solutions", st.solutions).value("fix_rate", st.fixRate());
  j.beginObject("by_quality");
  for (std::size_t q = 1; q < st.by_quality.size(); ++q)
    if (st.by_quality[q]) j.value(qualityName(static_cast<Quality>(q)), st.by_quality[q]);
  j.endObject();
  j.value("rejected_observations", st.rejected_obs).value("gated_fixes", st.gated_fixes);
  j.value("window_restarts", st.window_restarts);
  std::map<std::string, std::size_t> events;
  for (const auto& e : st.events) ++events[e.what];
  j.beginObject("events");
  for (const auto& [what, n] : events) j.value(what, n);
  j.endObject();
  j.value("warnings", st.warnings).value("seconds", st.seconds);
  j.endObject();
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write summary " + path);
  f << j.str();
}

void writeEventsCsv(const std::string& path, const pipeline::RunStats& st) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write events " + path);
  f << "# canyon solve: estimator events; GPS week, seconds of week, event\n";
  for (const auto& e : st.events)
    f << fmt::format("{},{:.3f},{}{}{}\n", e.time.week(), e.time.tow(), e.what, e.detail.empty() ? "" : " ", e.detail);
}

}  // namespace canyon::app

// RINEX observation layouts: which column of a data record holds which signal, per system,
// from the RINEX 3 types of the header or the RINEX 2 types mapped to RINEX 3 codes. Part of
// the ObsReader of rinex_obs_parser.h.
#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "gnss/rinex_obs_parser.h"

namespace canyon::gnss::obs {
namespace {

/// Maps a RINEX 2 code ("C1", "P2", "L5") to RINEX 3 for a system; nullopt if it has none.
/// The phase, Doppler and SNR of a band take the attribute of its pseudorange, preferring C/A
/// on L1 and P(Y) on L2, so a file with C1, L1, C2, L2 and no P2 pairs L2 with C2 as L2C.
std::optional<std::string> mapV2Code(std::string_view code, System sys, const std::vector<std::string>& all) {
  if (code.size() != 2) return std::nullopt;
  const char type = code[0], band = code[1];
  const char kind = type == 'P' ? 'C' : type;
  if (kind != 'C' && kind != 'L' && kind != 'D' && kind != 'S') return std::nullopt;
  const auto has = [&](const char* c) { return std::find(all.begin(), all.end(), c) != all.end(); };
  char out_band = band, attr = 0;
  switch (sys) {
    case System::GPS:
    case System::GLO: {
      const char precise = sys == System::GPS ? 'W' : 'P';
      if (band == '1') {
        const char tracked = has("C1") || !has("P1") ? 'C' : precise;
        attr = type == 'C' ? 'C' : type == 'P' ? precise : tracked;
      } else if (band == '2') {
        const char civil = sys == System::GPS ? 'X' : 'C';
        const char tracked = has("P2") || !has("C2") ? precise : civil;
        attr = type == 'C' ? civil : type == 'P' ? precise : tracked;
      } else if (band == '5' && sys == System::GPS && type != 'P') {
        attr = 'X';
      }
      break;
    }
    case System::GAL:
    case System::QZS:
    case System::SBS:
      if (type == 'P') break;
      attr = (sys != System::GAL && band == '1') ? 'C' : 'X';
      break;
    case System::BDS:  // RINEX 2.12 draft: B1 written as band 1 or 2
      if (type == 'P') break;
      out_band = band == '1' ? '2' : band;
      attr = 'I';
      break;
    case System::IRN:
      if (type != 'P') attr = 'A';
      break;
  }
  if (attr == 0 || carrierFrequency(sys, out_band) == 0.0) return std::nullopt;
  return std::string{kind, out_band, attr};
}

}  // namespace

void ObsReader::buildLayout(SystemLayout& layout, char sys, const std::vector<std::string>& codes) {
  layout.defined = true;
  layout.columns.assign(codes.size(), Column{});
  const auto all = scale_all_.find(sys);
  for (std::size_t i = 0; i < codes.size(); ++i) {
    const std::string& c = codes[i];
    if (c.size() != 3) continue;
    const char kind = c[0];
    if ((kind != 'C' && kind != 'L' && kind != 'D' && kind != 'S') || !isDigit(c[1]) || c[2] == ' ') continue;
    const std::pair<char, char> sig{c[1], c[2]};
    auto it = std::find(layout.signals.begin(), layout.signals.end(), sig);
    if (it == layout.signals.end()) it = layout.signals.insert(layout.signals.end(), sig);
    const int index = static_cast<int>(it - layout.signals.begin());
    // A code listed twice: keep the first column, so the value is not overwritten.
    const bool dup =
        std::any_of(layout.columns.begin(), layout.columns.begin() + static_cast<long>(i),
                    [&](const Column& col) { return col.signal == index && col.kind == kind; });
    if (dup) continue;
    Column& col = layout.columns[i];
    col.signal = index;
    col.kind = kind;
    if (const auto s = scales_.find({sys, c}); s != scales_.end())
      col.scale = s->second;
    else if (all != scale_all_.end())
      col.scale = all->second;
  }
}

void ObsReader::buildV3Layouts() {
  for (const auto& [sys, codes] : data_.header.obs_types)
    buildLayout(layouts_[systemIndex(*systemFromChar(sys))], sys, codes);
}

std::vector<std::string> ObsReader::v2Codes(System sys) const {
  std::vector<std::string> out;
  for (const auto& t : v2_types_) {
    const auto c = mapV2Code(t, sys, v2_types_);
    out.push_back(c ? *c : "X" + t);  // unmapped: a placeholder that no layout stores
  }
  return out;
}

void ObsReader::v2HeaderTypes() {
  for (int i = 0; i < kNumSystems; ++i) {
    const auto sys = static_cast<System>(i);
    if (!layouts_[i].defined && systemChar(sys) != data_.header.file_system) continue;
    auto& out = data_.header.obs_types[systemChar(sys)];
    for (auto& c : v2Codes(sys))
      if (c[0] != 'X') out.push_back(std::move(c));
  }
}

const SystemLayout& ObsReader::layoutFor(System sys) {
  SystemLayout& l = layouts_[systemIndex(sys)];
  if (v2_ && !l.defined) buildLayout(l, systemChar(sys), v2Codes(sys));
  return l;
}

}  // namespace canyon::gnss::obs

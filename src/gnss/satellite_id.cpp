#include "gnss/satellite_id.h"

#include <fmt/format.h>

namespace canyon::gnss {
namespace {
constexpr char kChars[kNumSystems] = {'G', 'R', 'E', 'C', 'J', 'S', 'I'};
constexpr double kF1 = 1575.42e6, kF2 = 1227.60e6, kF5 = 1176.45e6;
}  // namespace

char systemChar(System s) { return kChars[systemIndex(s)]; }

std::optional<System> systemFromChar(char c) {
  for (int i = 0; i < kNumSystems; ++i)
    if (kChars[i] == c) return static_cast<System>(i);
  return std::nullopt;
}

int systemIndex(System s) { return static_cast<int>(s); }

std::string SatId::toString() const { return fmt::format("{}{:02d}", systemChar(sys), prn); }

std::optional<SatId> SatId::parse(std::string_view s) {
  if (s.empty() || s.size() > 3) return std::nullopt;
  System sys = System::GPS;
  std::string_view num = s;
  if (s[0] != ' ' && (s[0] < '0' || s[0] > '9')) {
    auto sy = systemFromChar(s[0]);
    if (!sy) return std::nullopt;
    sys = *sy;
    num = s.substr(1);
  }
  int prn = 0, digits = 0;
  for (char c : num) {
    if (c == ' ' && digits == 0) continue;
    if (c < '0' || c > '9') return std::nullopt;
    prn = prn * 10 + (c - '0');
    ++digits;
  }
  if (digits == 0 || prn < 1) return std::nullopt;
  // RINEX 3: SBAS PRN 120-158 written as S20-S58; QZSS 193-202 written J01-J10.
  if (prn > 99) return std::nullopt;
  return SatId{sys, static_cast<uint8_t>(prn)};
}

bool isBdsGeo(SatId s) { return s.sys == System::BDS && (s.prn <= 5 || s.prn >= 59); }

double carrierFrequency(System sys, char band, int glo_k) {
  switch (sys) {
    case System::GPS:
    case System::QZS:
    case System::SBS:
      if (band == '1') return kF1;
      if (band == '2') return kF2;
      if (band == '5') return kF5;
      if (band == '6' && sys == System::QZS) return 1278.75e6;
      return 0.0;
    case System::GAL:
      if (band == '1') return kF1;
      if (band == '5') return kF5;
      if (band == '7') return 1207.140e6;
      if (band == '8') return 1191.795e6;
      if (band == '6') return 1278.75e6;
      return 0.0;
    case System::BDS:
      if (band == '2') return 1561.098e6;  // B1I (RINEX 3.02+: C2x)
      if (band == '1') return kF1;         // B1C
      if (band == '5') return kF5;         // B2a
      if (band == '7') return 1207.140e6;  // B2I/B2b
      if (band == '8') return 1191.795e6;  // B2a+b
      if (band == '6') return 1268.52e6;   // B3I
      return 0.0;
    case System::GLO:
      if (band == '1') return 1602.0e6 + 0.5625e6 * glo_k;
      if (band == '2') return 1246.0e6 + 0.4375e6 * glo_k;
      if (band == '4') return 1600.995e6;
      if (band == '6') return 1248.06e6;
      if (band == '3') return 1202.025e6;
      return 0.0;
    case System::IRN:
      if (band == '5') return kF5;
      if (band == '9') return 2492.028e6;
      return 0.0;
  }
  return 0.0;
}

}  // namespace canyon::gnss

#pragma once
// Constellations, satellite identifiers and carrier frequencies.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace canyon::gnss {

enum class System : uint8_t { GPS, GLO, GAL, BDS, QZS, SBS, IRN };
inline constexpr int kNumSystems = 7;

/// RINEX system letter: G R E C J S I.
char systemChar(System s);
std::optional<System> systemFromChar(char c);
int systemIndex(System s);  ///< 0..kNumSystems-1, for per-system arrays
/// The receiver-clock group of a system in single-point positioning: QZSS shares GPS's (QZSST
/// is steered to GPST and its L1 C/A, L2C and L5 are GPS-interoperable, as RTKLIB treats it), so
/// its two to four satellites add geometry instead of only estimating their own clock.
inline int clockSystemIndex(System s) { return systemIndex(s == System::QZS ? System::GPS : s); }

/// A satellite: system and PRN (GLONASS slot number, BeiDou PRN, QZSS PRN 1..10 as in RINEX 3).
struct SatId {
  System sys = System::GPS;
  uint8_t prn = 0;

  /// "G05", "C12", "R24".
  std::string toString() const;
  /// Parses "G05", "G 5", "R24"; RINEX 2 blank system means GPS.
  static std::optional<SatId> parse(std::string_view s);
  auto operator<=>(const SatId&) const = default;
};

/// BeiDou GEO satellites (PRN 1-5 and 59-63) need the special orbit rotation (BDS-SIS-ICD 5.2.4.12).
bool isBdsGeo(SatId s);

/// Carrier frequency in Hz of a RINEX 3 band digit ('1','2','5','6','7','8') for a system.
/// GLONASS FDMA bands need the frequency channel k (-7..6). Returns 0 if not defined.
double carrierFrequency(System sys, char band, int glo_k = 0);

}  // namespace canyon::gnss

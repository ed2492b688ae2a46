#pragma once
// Decoding one RINEX navigation record (its numbers already read from the fixed columns) into
// an ephemeris, with the time-scale conversions and plausibility checks of the reader.
//
// Field order (RINEX 3.04 Table A6-A14; RINEX 2.11 Tables A4, A11 are the same per system):
//  v[0..2]  epoch line: af0 af1 af2 (GLONASS: -TauN, +GammaN, message frame time)
//  v[3..6]  orbit 1: IODE Crs dn M0              (GLONASS: X Xdot Xacc health, km...)
//  v[7..10] orbit 2: Cuc e Cus sqrtA             (GLONASS: Y Ydot Yacc freq number)
//  v[11..14] orbit 3: toe Cic OMEGA0 Cis         (GLONASS: Z Zdot Zacc age of information)
//  v[15..18] orbit 4: i0 Crc omega OMEGADOT
//  v[19..22] orbit 5: IDOT codes/data sources/spare, week, L2P flag/spare
//  v[23..26] orbit 6: accuracy health TGD/BGD E5a/TGD1  IODC/BGD E5b/TGD2
//  v[27..30] orbit 7: transmission time, fit interval/AODC, spare, spare
#include <array>
#include <string>

#include "common/time.h"
#include "gnss/ephemeris.h"

namespace canyon::gnss::nav {

inline constexpr int kMaxRecordValues = 31;

struct RawRecord {
  SatId sat;
  CalendarTime epoch;  ///< as printed, in the system's own time scale (GLONASS: UTC)
  std::array<double, kMaxRecordValues> v{};
};

/// Number of BROADCAST ORBIT lines after the epoch line.
int orbitLines(System sys, double version);

/// Decode a GPS/Galileo/BeiDou/QZSS record. Returns an empty string on success, else the reason
/// the record is unusable.
std::string decodeKepler(const RawRecord& r, KeplerEphemeris& out);
/// Decode a GLONASS record (km -> m; RINEX -TauN -> tau_n; epoch UTC -> GPST).
std::string decodeGlonass(const RawRecord& r, GlonassEphemeris& out);

/// Start of week `w` of the system's own week count (BDT for BeiDou, GPS weeks otherwise), as
/// GPS time. RINEX 3 numbers Galileo weeks like GPS weeks.
GpsTime systemWeekStart(System sys, int w);
/// The system's week containing t (BDT week for BeiDou, GPS week otherwise).
int systemWeek(System sys, GpsTime t);

}  // namespace canyon::gnss::nav

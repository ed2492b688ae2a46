#pragma once
// Private to the RINEX observation reader (rinex_obs_*.cpp): the ObsReader class and what its
// parts share. Not for use elsewhere; the public interface is rinex_obs.h.
//
// RINEX observation reader, versions 2.10/2.11 and 3.00-3.05 (RINEX 4 observation files share
// the 3.05 layout and are read the same way).
//
// Structure: the header fixes, per system, which column of a record holds which signal (a
// "layout"); the data section is then read epoch by epoch. Damage inside an epoch throws a
// private Damage, which the epoch loop turns into a warning and a resync at the next line that
// looks like an epoch header. Only the header can make the whole file unusable, or damage in
// more than kMaxDamagedShare of the epochs.
//
// Choices worth knowing:
//  - LLI and SSI are kept for the phase of each signal (SignalObs has one pair). SSI falls back
//    to the first other field of the signal that carries one; LLI of code/Doppler is dropped.
//  - A signal with no value at all is dropped, and so is a satellite left without signals.
//  - Event records (flags 2-5) and cycle-slip records (flag 6) are skipped, not interpreted;
//    header records inside a flag-4 event do not change the layout.
//  - RINEX 2 "WAVELENGTH FACT L1/2" is ignored (half-cycle phase of old codeless receivers).
//  - Epoch time tags are converted from the file's time system (TIME OF FIRST OBS) to GPST.
//
// Files: rinex_obs_reader.cpp (entry points, the damage verdict), rinex_obs_header.cpp (header
// records), rinex_obs_layout.cpp (signal layouts, RINEX 2 code mapping), rinex_obs_epochs.cpp
// (data records, damage and resync).
#include <array>
#include <bitset>
#include <cstddef>
#include <cstdint>
#include <istream>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "gnss/rinex_common.h"
#include "gnss/rinex_obs.h"

namespace canyon::gnss::obs {

inline constexpr std::size_t kMaxLineLength = 4096;
inline constexpr int kMaxSatellites = 200;  // per epoch; more is damage, not a big receiver
inline constexpr int kMaxObsTypes = 200;    // per system
inline constexpr std::size_t kMaxHeaderLines = 10000;
inline constexpr std::size_t kMinDamagedForError = 3;  // a share of 1 in 2 epochs is not yet a pattern
inline constexpr int kV2TypesPerLine = 9, kV2ObsPerLine = 5;
inline constexpr int kV3TypesPerLine = 13;

enum class TimeSystem { kGps, kGlo, kUtc, kBdt };

/// Where one observation column goes. signal < 0: the column is not stored (X channel
/// numbers, I ionosphere delays, codes we cannot map).
struct Column {
  int signal = -1;
  char kind = 0;  // 'C', 'L', 'D' or 'S'
  double scale = 1.0;
};

struct SystemLayout {
  bool defined = false;
  std::vector<Column> columns;
  std::vector<std::pair<char, char>> signals;  // (band, attribute)
};

/// A signal being assembled from its fields.
struct SignalScratch {
  SignalObs obs;
  uint8_t phase_ssi = 0, other_ssi = 0;
};

/// A damaged epoch: where and why.
struct Damage {
  std::size_t line;
  std::string reason;
};

/// Header labels that may follow an event record (flag 2-5); used to tell such a record from
/// an epoch line when the announced count is wrong.
bool isKnownHeaderLabel(std::string_view label);

/// RINEX 2 epoch line: " yy mm dd hh mm ss.sssssss  f nnn" (date may be blank for events).
/// Observation lines never match: their decimal points sit at columns 10, 26, 42, ...
bool looksLikeV2Epoch(std::string_view line);

class ObsReader {
 public:
  ObsReader(std::istream& in, const std::string& name, Diagnostics& diag)
      : lines_(in, kMaxLineLength), name_(name), diag_(diag) {}

  ObsData read();

 private:
  // ---- header (rinex_obs_header.cpp) ----
  [[noreturn]] void fail(std::string reason) const;
  void headerWarn(std::string reason);
  void readHeader();
  void readVersionLine(std::string_view line);
  void readVector(std::string_view line, Eigen::Vector3d& v, std::string_view what);
  void headerRecord(std::string_view line, std::string_view label, ObsHeader& h);
  void obsTypesV3(std::string_view line, ObsHeader& h);
  void obsTypesV2(std::string_view line);
  /// RINEX 3.00-3.02 wrote BeiDou B1I as band 1; 3.03 moved it to band 2 (band 1 is B1C now).
  std::string normaliseV3Code(char sys, std::string_view code) const;
  void phaseShift(std::string_view line, ObsHeader& h);
  void glonassSlots(std::string_view line, ObsHeader& h);
  void scaleFactor(std::string_view line);
  void firstObs(std::string_view line, ObsHeader& h);
  static bool validDate(const CalendarTime& c);
  GpsTime toGps(const CalendarTime& c) const;

  // ---- layouts (rinex_obs_layout.cpp) ----
  /// Builds the column layout of a system from its list of RINEX 3 codes.
  void buildLayout(SystemLayout& layout, char sys, const std::vector<std::string>& codes);
  void buildV3Layouts();
  std::vector<std::string> v2Codes(System sys) const;
  /// RINEX 2 types, mapped, for the file's system and each system met in the data.
  void v2HeaderTypes();
  const SystemLayout& layoutFor(System sys);

  // ---- data (rinex_obs_epochs.cpp) ----
  void damage(const Damage& d);
  bool isEpochLine(std::string_view line) const;
  /// Skips to the next line that looks like an epoch header and leaves it to be read next.
  void resync();
  /// Next line of the epoch that began at `epoch_line`; an epoch header there means the
  /// epoch was cut short.
  std::string_view nextRecordLine(std::size_t epoch_line, const char* what, int index, int count);
  void readData();
  void readEpoch(std::string_view line);
  CalendarTime epochTime(std::string_view line, std::size_t at) const;
  /// Flags 2-5 announce `count` special records (header lines); they are skipped.
  void skipEventRecords(std::size_t at, int count);
  SatId satId(std::string_view f, std::size_t line, std::size_t col, bool blank_is_gps) const;
  void checkRepeat(SatId id, std::size_t line);
  void readSatsV3(std::size_t at, int count, ObsEpoch& epoch);
  void readSatsV2(std::string_view first, std::size_t at, int count, ObsEpoch& epoch);
  void beginSat(const SystemLayout& layout);
  /// One F14.3 value with its LLI and SSI digits.
  void readField(std::string_view line, std::size_t col, const Column& c, std::size_t ln, System sys,
                 std::size_t j);
  std::string typeName(System sys, std::size_t j) const;
  void endSat(SatId id, const SystemLayout& layout, ObsEpoch& epoch);
  static bool hasValue(const SignalObs& s);

  LineReader lines_;
  const std::string& name_;
  Diagnostics& diag_;
  ObsData data_;
  bool v2_ = false;
  bool bds_b1_is_band1_ = false;
  TimeSystem time_system_ = TimeSystem::kGps;
  bool has_time_system_ = false;
  CalendarTime first_obs_cal_;
  // Header records spread over continuation lines.
  char pending_sys_ = ' ';
  int pending_types_ = 0;
  std::vector<std::string> v2_types_;
  int v2_count_ = 0;
  char scale_sys_ = 0;
  int scale_ = 1;
  std::map<std::pair<char, std::string>, int> scales_;
  std::map<char, int> scale_all_;
  std::array<SystemLayout, kNumSystems> layouts_;
  // Per-epoch scratch, reused to keep the hot loop free of allocations.
  std::vector<SignalScratch> scratch_;
  std::vector<SatId> sat_list_;
  std::bitset<kNumSystems * 100> seen_;
  // Damage bookkeeping.
  std::size_t damaged_ = 0, first_damage_line_ = 0;
  std::string first_damage_;
};

}  // namespace canyon::gnss::obs

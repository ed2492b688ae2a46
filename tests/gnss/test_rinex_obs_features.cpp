// Smaller features of the RINEX observation reader: code normalisation, time systems, line
// endings, scale factors, RINEX 2 code mapping, strict mode.
#include <gtest/gtest.h>

#include <sstream>

#include "gnss/rinex_obs.h"

namespace canyon::gnss {
namespace {

std::string hdr(std::string content, const char* label) {
  content.resize(60, ' ');
  return content + label + "\n";
}

std::string v3Header(const std::string& version_line, const std::string& records) {
  return hdr(version_line, "RINEX VERSION / TYPE") + records + hdr("", "END OF HEADER");
}

ObsData read(const std::string& text, Diagnostics& diag) {
  std::istringstream in(text);
  return readRinexObs(in, "t.obs", diag);
}

ObsData readClean(const std::string& text) {
  Diagnostics diag;
  ObsData d = read(text, diag);
  EXPECT_EQ(diag.count(), 0u);
  for (const auto& w : diag.warnings()) ADD_FAILURE() << w.toString();
  return d;
}

TEST(RinexObsFeatures, Bds302B1IsMovedToBand2) {
  const std::string text = v3Header("     3.02           OBSERVATION DATA    C",
                                    hdr("C    4 C1I L1I D1I S1I", "SYS / # / OBS TYPES") +
                                        hdr("C L1I  0.25000", "SYS / PHASE SHIFT")) +
                           "> 2016 01 02 03 04  5.0000000  0  1\n"
                           "C11  23300000.500   121300000.250        -100.000          40.000\n";
  const ObsData d = readClean(text);
  EXPECT_EQ(d.header.obs_types.at('C'), (std::vector<std::string>{"C2I", "L2I", "D2I", "S2I"}));
  EXPECT_DOUBLE_EQ(d.header.phase_shifts.at({'C', "L2I"}), 0.25);
  ASSERT_EQ(d.epochs.size(), 1u);
  const SignalObs* b1 = d.epochs[0].sats[0].find('2', 'I');
  ASSERT_NE(b1, nullptr);
  EXPECT_DOUBLE_EQ(b1->phase_cyc, 121300000.25);
  // 3.03 and later: band 1 is B1C and stays.
  std::string v304 = text;
  v304.replace(5, 4, "3.04");
  EXPECT_EQ(readClean(v304).header.obs_types.at('C')[0], "C1I");
}

TEST(RinexObsFeatures, TimeSystemsAreConvertedToGpst) {
  const CalendarTime cal{2019, 4, 28, 15, 44, 33.5};
  const auto file = [](const char* sys_letter, const char* ts) {
    return v3Header(std::string("     3.04           OBSERVATION DATA    ") + sys_letter,
                    hdr("R    2 C1C L1C", "SYS / # / OBS TYPES") +
                        hdr(std::string("  2019     4    28    15    44   33.5000000     ") + ts,
                            "TIME OF FIRST OBS")) +
           "> 2019 04 28 15 44 33.5000000  0  1\n"
           "R05  21000000.000   112000000.000\n";
  };
  const GpsTime glo = GpsTime::fromGlonass(cal);
  EXPECT_EQ(readClean(file("M", "GLO")).epochs[0].time, glo);
  EXPECT_EQ(readClean(file("M", "GLO")).header.first_obs, glo);
  EXPECT_EQ(readClean(file("R", "   ")).epochs[0].time, glo);  // GLONASS-only default
  EXPECT_EQ(readClean(file("M", "UTC")).epochs[0].time, GpsTime::fromUtc(cal));
  EXPECT_EQ(readClean(file("M", "BDT")).epochs[0].time, GpsTime::fromCalendar(cal) + 14.0);
  EXPECT_EQ(readClean(file("M", "GAL")).epochs[0].time, GpsTime::fromCalendar(cal));
  EXPECT_EQ(readClean(file("M", "GPS")).epochs[0].time, GpsTime::fromCalendar(cal));
  EXPECT_EQ(glo - GpsTime::fromCalendar(cal), -3 * 3600.0 + 18.0);
  Diagnostics diag;
  EXPECT_EQ(read(file("M", "XYZ"), diag).epochs[0].time, GpsTime::fromCalendar(cal));
  EXPECT_EQ(diag.count(), 1u);  // unknown time system: warned, read as GPS
}

TEST(RinexObsFeatures, CrLfAndCrLineEndings) {
  const std::string text =
      v3Header("     3.04           OBSERVATION DATA    G", hdr("G    2 C1C L1C", "SYS / # / OBS TYPES")) +
      "> 2020 01 01 00 00  0.0000000  0  1\nG01  20000000.000 5 100000000.00012\n";
  for (const char* eol : {"\r\n", "\r"}) {
    std::string t;
    for (char c : text) c == '\n' ? t += eol : t += c;
    const ObsData d = readClean(t);
    ASSERT_EQ(d.epochs.size(), 1u);
    EXPECT_EQ(d.epochs[0].sats[0].signals[0].lli, 1);
    EXPECT_EQ(d.epochs[0].sats[0].signals[0].ssi, 2);
  }
}

TEST(RinexObsFeatures, ScaleFactorDividesValues) {
  const std::string text =
      v3Header("     3.04           OBSERVATION DATA    G", hdr("G    3 C1C L1C S1C", "SYS / # / OBS TYPES") +
                                                                hdr("G   10   1 L1C", "SYS / SCALE FACTOR")) +
      "> 2020 01 01 00 00  0.0000000  0  1\n"
      "G01  20000000.000  1156100004.560          45.000\n";
  const ObsData d = readClean(text);
  const SignalObs& s = d.epochs[0].sats[0].signals[0];
  EXPECT_DOUBLE_EQ(s.phase_cyc, 115610000.456);
  EXPECT_DOUBLE_EQ(s.code_m, 20000000.0);
}

TEST(RinexObsFeatures, Rinex2CivilL2AndBlankSystemLetters) {
  // C1 L1 C2 L2 without P2: the phase pairs with the L2C code. GPS file, blank system letters,
  // a date-less event record (flag 4) with one comment.
  const std::string text = hdr("     2.11           OBSERVATION DATA    G", "RINEX VERSION / TYPE") +
                           hdr("     4    C1    L1    C2    L2", "# / TYPES OF OBSERV") +
                           hdr("", "END OF HEADER") +
                           " 21  3  4  5  6  7.0000000  0  2 12G07\n"
                           "  20000000.000   105000000.000    20000001.000    82000000.000\n"
                           "  21000000.000   106000000.000\n"
                           "                            4  1\n" +
                           hdr("SPLICED", "COMMENT");
  const ObsData d = readClean(text);
  EXPECT_EQ(d.header.obs_types.at('G'), (std::vector<std::string>{"C1C", "L1C", "C2X", "L2X"}));
  ASSERT_EQ(d.epochs.size(), 1u);
  EXPECT_EQ(d.epochs[0].time, GpsTime::fromCalendar({2021, 3, 4, 5, 6, 7.0}));
  ASSERT_EQ(d.epochs[0].sats.size(), 2u);
  EXPECT_EQ(d.epochs[0].sats[0].sat, (SatId{System::GPS, 12}));
  EXPECT_DOUBLE_EQ(d.epochs[0].sats[0].find('2', 'X')->phase_cyc, 82000000.0);
  EXPECT_EQ(d.epochs[0].sats[1].signals.size(), 1u);
}

TEST(RinexObsFeatures, Rinex2ElevenTypesOnTwoHeaderLinesAndThreeRecordLines) {
  std::string rec =
      "  20000001.000    20000002.000    20000003.000    20000004.000    20000005.000\n"
      "  20000006.000    20000007.000    20000008.000    20000009.000    20000010.000\n"
      "  20000011.000\n";
  const std::string text =
      hdr("     2.11           OBSERVATION DATA    M (MIXED)", "RINEX VERSION / TYPE") +
      hdr("    11    C1    L1    D1    S1    P1    C2    P2    L2    D2", "# / TYPES OF OBSERV") +
      hdr("          S2    C5", "# / TYPES OF OBSERV") + hdr("", "END OF HEADER") +
      " 19  9  1  0  0  0.0000000  1  2G01E11\n" + rec + rec;
  const ObsData d = readClean(text);
  EXPECT_EQ(d.header.obs_types.at('G'), (std::vector<std::string>{"C1C", "L1C", "D1C", "S1C", "C1W", "C2X",
                                                                  "C2W", "L2W", "D2W", "S2W", "C5X"}));
  // Galileo has no band 2 and no P code: only C1, L1, D1, S1 and C5 are kept.
  EXPECT_EQ(d.header.obs_types.at('E'), (std::vector<std::string>{"C1X", "L1X", "D1X", "S1X", "C5X"}));
  ASSERT_EQ(d.epochs.size(), 1u);
  EXPECT_EQ(d.epochs[0].flag, 1);
  const SatObs& g = d.epochs[0].sats[0];
  EXPECT_DOUBLE_EQ(g.find('2', 'W')->cn0_dbhz, 20000010.0);
  EXPECT_DOUBLE_EQ(g.find('5', 'X')->code_m, 20000011.0);
  EXPECT_DOUBLE_EQ(g.find('2', 'X')->code_m, 20000006.0);
  const SatObs& e = d.epochs[0].sats[1];
  EXPECT_EQ(e.signals.size(), 2u);
  EXPECT_DOUBLE_EQ(e.find('1', 'X')->cn0_dbhz, 20000004.0);
  EXPECT_DOUBLE_EQ(e.find('5', 'X')->code_m, 20000011.0);
}

TEST(RinexObsFeatures, HeaderOnlyAndEmptyEpochs) {
  const std::string head =
      v3Header("     3.05           OBSERVATION DATA    M", hdr("E    1 C1C", "SYS / # / OBS TYPES"));
  EXPECT_TRUE(readClean(head).epochs.empty());
  const ObsData d = readClean(head + "> 2020 01 01 00 00  0.0000000  0  0\n\n   \n");
  ASSERT_EQ(d.epochs.size(), 1u);
  EXPECT_TRUE(d.epochs[0].sats.empty());
  // A satellite line with no value (here only an X channel number) is dropped.
  const std::string x =
      v3Header("     3.04           OBSERVATION DATA    M", hdr("E    2 X1  C1C", "SYS / # / OBS TYPES")) +
      "> 2020 01 01 00 00  0.0000000  0  2\nE01         9.000\nE02         9.000    20000000.000\n";
  const ObsData dx = readClean(x);
  ASSERT_EQ(dx.epochs[0].sats.size(), 1u);
  EXPECT_EQ(dx.epochs[0].sats[0].sat, (SatId{System::GAL, 2}));
}

TEST(RinexObsFeatures, StrictModeTurnsAWarningIntoAnError) {
  const std::string text =
      v3Header("     3.04           OBSERVATION DATA    G", hdr("G    1 C1C", "SYS / # / OBS TYPES")) +
      "> 2020 01 01 00 00  0.0000000  0  1\nG01  2000000x.000\n"
      "> 2020 01 01 00 00  1.0000000  0  1\nG01  20000000.000\n";
  Diagnostics lenient;
  EXPECT_EQ(read(text, lenient).epochs.size(), 1u);
  ASSERT_EQ(lenient.warnings().size(), 1u);
  EXPECT_EQ(lenient.warnings()[0].line, 5u);
  EXPECT_NE(lenient.warnings()[0].reason.find("C1C"), std::string::npos) << lenient.warnings()[0].reason;
  Diagnostics strict(true);
  EXPECT_THROW(read(text, strict), InputError);
}

}  // namespace
}  // namespace canyon::gnss

// Unit tests of the RINEX observation reader on small inline files (2.11 and 3.04).
#include <gtest/gtest.h>

#include <sstream>

#include "gnss/rinex_obs.h"

namespace canyon::gnss {
namespace {

// RINEX 3.04: a 16-type GPS record (259 columns) with blank fields, LLI/SSI digits, a flag-1
// epoch with a receiver clock offset, event records (flags 5 and 4) and a cycle-slip record
// (flag 6) that must all be skipped.
constexpr const char* kV3 = R"(     3.04           OBSERVATION DATA    M                   RINEX VERSION / TYPE
unit test                                                   PGM / RUN BY / DATE
SITE A                                                      MARKER NAME
1234                JAVAD TRE_3         4.0                 REC # / TYPE / VERS
5678                TRM59800.00     NONE                    ANT # / TYPE
 -3817680.9841  3562840.0688  3650158.4543                  APPROX POSITION XYZ
        1.2340        0.0100       -0.0200                  ANTENNA: DELTA H/E/N
G   16 C1C L1C D1C S1C C2W L2W D2W S2W C2L L2L D2L S2L C5Q  SYS / # / OBS TYPES
       L5Q D5Q S5Q                                          SYS / # / OBS TYPES
R    4 C1C L1C D1C S1C                                      SYS / # / OBS TYPES
E    4 C1C L1C C5Q L5Q                                      SYS / # / OBS TYPES
G L2L -0.25000                                              SYS / PHASE SHIFT
     1.000                                                  INTERVAL
  2024     6    24     8    20    0.0000000     GPS         TIME OF FIRST OBS
    18                                                      LEAP SECONDS
  2 R01  1 R02 -4                                           GLONASS SLOT / FRQ #
                                                            END OF HEADER
> 2024 06 24 08 20  0.0000000  0  3
G05  22000000.123 7 115610000.45617     -1234.567          45.250    22000005.321 5  90085000.789 5      -961.234          38.000                                                                    22000003.500    86330000.250        -920.500          44.000
R01  19100000.111 8 102100000.22258      2500.333          50.000
E11  23300000.500   122400000.750    23300002.500    91400000.125
> 2024 06 24 08 20  1.0000000  1  1      0.000123456789
G05  22000300.000   115611500.000       -1234.000          45.000
> 2024 06 24 08 20  1.5000000  5  0
>                              4  2
ANTENNA HEIGHT CHANGED                                      COMMENT
        1.5000        0.0000        0.0000                  ANTENNA: DELTA H/E/N
> 2024 06 24 08 20  1.9000000  6  1
G05                 115611600.0001
> 2024 06 24 08 20  2.0000000  0  2
E11  23300600.500   122403000.750
R01  19100600.111 8 102103000.222 8
)";

// RINEX 2.11 mixed: 7 types (each satellite wraps onto a second line), 14 satellites (the
// epoch line continues), an event record (flag 4) with a comment, a receiver clock offset.
constexpr const char* kV2 = R"(     2.11           OBSERVATION DATA    M (MIXED)           RINEX VERSION / TYPE
teqc  2019Feb25     NOAA/NOS/NGS        20190901 00:00:00UTCPGM / RUN BY / DATE
ABCD                                                        MARKER NAME
5040K70000          TRIMBLE NETR9       5.37                REC # / TYPE / VERS
1441116123          TRM57971.00     NONE                    ANT # / TYPE
  1111111.1111 -2222222.2222  3333333.3333                  APPROX POSITION XYZ
        0.0830        0.0000        0.0000                  ANTENNA: DELTA H/E/N
     1     1                                                WAVELENGTH FACT L1/2
     7    C1    P1    L1    D1    S1    P2    L2            # / TYPES OF OBSERV
    30.000                                                  INTERVAL
  2019     9     1     0     0    0.0000000     GPS         TIME OF FIRST OBS
                                                            END OF HEADER
 19  9  1  0  0  0.0000000  0 14G01G02G03G04G05G06G07G08G09G10G11G12
                                R03R04
  20000000.001    20000000.500   105000000.250 6      -100.500          40.000
  20000004.250    82000000.750 5
  20100000.001    20100000.500   105000001.250 6      -101.500          41.000
  20100004.250    82000001.750 5
  20200000.001    20200000.500   105000002.25016      -102.500          42.000
  20200004.250    82000002.750 5
  20300000.001                   105000003.250 6      -103.500          43.000
                  82000003.750 5
  20400000.001    20400000.500   105000004.250 6      -104.500          44.000
  20400004.250    82000004.750 5
  20500000.001    20500000.500   105000005.250 6      -105.500          45.000
  20500004.250    82000005.750 5
  20600000.001    20600000.500   105000006.250 6      -106.500          46.000
  20600004.250    82000006.750 5
  20700000.001    20700000.500   105000007.250 6      -107.500          47.000
  20700004.250    82000007.750 5
  20800000.001    20800000.500   105000008.250 6      -108.500          48.000
  20800004.250    82000008.750 5
  20900000.001    20900000.500   105000009.250 6      -109.500          49.000
  20900004.250    82000009.750 5
  21000000.001    21000000.500   105000010.250 6      -110.500          50.000
  21000004.250    82000010.750 5
  21100000.001    21100000.500   105000011.250 6      -111.500          51.000
  21100004.250    82000011.750 5
  21200000.001    21200000.500   105000012.250 6      -112.500          52.000
  21200004.250    82000012.750 5
  21300000.001    21300000.500   105000013.250 6      -113.500          53.000
  21300004.250    82000013.750 5
 19  9  1  0  0 30.0000000  4  1
A COMMENT INSIDE AN EVENT                                   COMMENT
 19  9  1  0  1  0.0000000  0  2G01R03                              -0.000012345
  21000000.000    21000000.500   106000000.125         -50.000          41.000
  21000004.000    83000000.500
  21000001.000    21000001.500   106000001.125         -50.000          41.000
  21000005.000    83000001.500
)";

ObsData readString(const std::string& text, Diagnostics& diag) {
  std::istringstream in(text);
  return readRinexObs(in, "inline.obs", diag);
}

GpsTime at(int y, int mo, int d, int h, int mi, double s) {
  return GpsTime::fromCalendar({y, mo, d, h, mi, s});
}

TEST(RinexObsV3, ReadsHeader) {
  Diagnostics diag;
  const ObsData data = readString(kV3, diag);
  EXPECT_EQ(diag.count(), 0u);
  const ObsHeader& h = data.header;
  EXPECT_DOUBLE_EQ(h.version, 3.04);
  EXPECT_EQ(h.file_system, 'M');
  EXPECT_EQ(h.marker_name, "SITE A");
  EXPECT_EQ(h.receiver_type, "JAVAD TRE_3");
  EXPECT_EQ(h.antenna_type, "TRM59800.00     NONE");
  EXPECT_EQ(h.program, "unit test");
  EXPECT_DOUBLE_EQ(h.approx_pos.x(), -3817680.9841);
  EXPECT_DOUBLE_EQ(h.approx_pos.z(), 3650158.4543);
  EXPECT_DOUBLE_EQ(h.antenna_delta_hen.x(), 1.234);
  EXPECT_DOUBLE_EQ(h.antenna_delta_hen.z(), -0.02);
  ASSERT_EQ(h.obs_types.at('G').size(), 16u);
  EXPECT_EQ(h.obs_types.at('G')[12], "C5Q");
  EXPECT_EQ(h.obs_types.at('G')[15], "S5Q");  // from the continuation line
  EXPECT_EQ(h.obs_types.at('R').size(), 4u);
  EXPECT_DOUBLE_EQ(h.phase_shifts.at({'G', "L2L"}), -0.25);
  EXPECT_EQ(h.glonass_slots.at(1), 1);
  EXPECT_EQ(h.glonass_slots.at(2), -4);
  EXPECT_DOUBLE_EQ(h.interval_s, 1.0);
  EXPECT_EQ(h.leap_seconds, 18);
  EXPECT_TRUE(h.has_first_obs);
  EXPECT_EQ(h.first_obs, at(2024, 6, 24, 8, 20, 0.0));
}

TEST(RinexObsV3, ReadsValuesAndFlags) {
  Diagnostics diag;
  const ObsData data = readString(kV3, diag);
  ASSERT_EQ(data.epochs.size(), 3u);  // events (flags 4, 5) and cycle slips (flag 6) skipped
  const ObsEpoch& e0 = data.epochs[0];
  EXPECT_EQ(e0.time, at(2024, 6, 24, 8, 20, 0.0));
  EXPECT_EQ(e0.flag, 0);
  ASSERT_EQ(e0.sats.size(), 3u);
  const SatObs* g05 = e0.find({System::GPS, 5});
  ASSERT_NE(g05, nullptr);
  ASSERT_EQ(g05->signals.size(), 3u);  // 1C, 2W, 5Q; 2L is all blank
  const SignalObs* l1 = g05->find('1', 'C');
  ASSERT_NE(l1, nullptr);
  EXPECT_DOUBLE_EQ(l1->code_m, 22000000.123);
  EXPECT_DOUBLE_EQ(l1->phase_cyc, 115610000.456);
  EXPECT_DOUBLE_EQ(l1->doppler_hz, -1234.567);
  EXPECT_DOUBLE_EQ(l1->cn0_dbhz, 45.25);
  EXPECT_EQ(l1->lli, 1);
  EXPECT_EQ(l1->ssi, 7);
  const SignalObs* l2 = g05->find('2', 'W');
  ASSERT_NE(l2, nullptr);
  EXPECT_EQ(l2->lli, 0);
  EXPECT_EQ(l2->ssi, 5);
  EXPECT_EQ(g05->find('2', 'L'), nullptr);
  const SignalObs* l5 = g05->find('5', 'Q');
  ASSERT_NE(l5, nullptr);
  EXPECT_DOUBLE_EQ(l5->phase_cyc, 86330000.25);
  EXPECT_DOUBLE_EQ(l5->cn0_dbhz, 44.0);
  const SatObs* r01 = e0.find({System::GLO, 1});
  ASSERT_NE(r01, nullptr);
  EXPECT_EQ(r01->signals[0].lli, 5);
  EXPECT_EQ(r01->signals[0].ssi, 8);
  const SatObs* e11 = e0.find({System::GAL, 11});
  ASSERT_NE(e11, nullptr);
  ASSERT_EQ(e11->signals.size(), 2u);
  EXPECT_TRUE(std::isnan(e11->signals[0].doppler_hz));
  EXPECT_DOUBLE_EQ(e11->find('5', 'Q')->phase_cyc, 91400000.125);

  const ObsEpoch& e1 = data.epochs[1];
  EXPECT_EQ(e1.flag, 1);
  EXPECT_DOUBLE_EQ(e1.rx_clock_offset_s, 0.000123456789);
  EXPECT_EQ(e1.time, at(2024, 6, 24, 8, 20, 1.0));
  const ObsEpoch& e2 = data.epochs[2];
  EXPECT_EQ(e2.time, at(2024, 6, 24, 8, 20, 2.0));
  ASSERT_EQ(e2.sats.size(), 2u);
  EXPECT_EQ(e2.sats[0].sat, (SatId{System::GAL, 11}));  // file order kept
  EXPECT_EQ(e2.sats[1].signals[0].ssi, 8);
}

TEST(RinexObsV2, ReadsHeaderAndMapsCodes) {
  Diagnostics diag;
  const ObsData data = readString(kV2, diag);
  EXPECT_EQ(diag.count(), 0u);
  const ObsHeader& h = data.header;
  EXPECT_DOUBLE_EQ(h.version, 2.11);
  EXPECT_EQ(h.file_system, 'M');
  EXPECT_EQ(h.marker_name, "ABCD");
  EXPECT_EQ(h.receiver_type, "TRIMBLE NETR9");
  EXPECT_DOUBLE_EQ(h.antenna_delta_hen.x(), 0.083);
  EXPECT_DOUBLE_EQ(h.interval_s, 30.0);
  const std::vector<std::string> gps{"C1C", "C1W", "L1C", "D1C", "S1C", "C2W", "L2W"};
  const std::vector<std::string> glo{"C1C", "C1P", "L1C", "D1C", "S1C", "C2P", "L2P"};
  EXPECT_EQ(h.obs_types.at('G'), gps);
  EXPECT_EQ(h.obs_types.at('R'), glo);
}

TEST(RinexObsV2, ReadsContinuedEpochsAndWrappedRecords) {
  Diagnostics diag;
  const ObsData data = readString(kV2, diag);
  ASSERT_EQ(data.epochs.size(), 2u);  // the flag-4 event is skipped
  const ObsEpoch& e0 = data.epochs[0];
  EXPECT_EQ(e0.time, at(2019, 9, 1, 0, 0, 0.0));
  ASSERT_EQ(e0.sats.size(), 14u);
  EXPECT_EQ(e0.sats[12].sat, (SatId{System::GLO, 3}));  // from the continuation line
  EXPECT_EQ(e0.sats[13].sat, (SatId{System::GLO, 4}));
  const SatObs& g03 = e0.sats[2];
  ASSERT_EQ(g03.sat, (SatId{System::GPS, 3}));
  const SignalObs* l1 = g03.find('1', 'C');
  ASSERT_NE(l1, nullptr);
  EXPECT_DOUBLE_EQ(l1->code_m, 20200000.001);
  EXPECT_DOUBLE_EQ(l1->phase_cyc, 105000002.25);
  EXPECT_DOUBLE_EQ(l1->doppler_hz, -102.5);
  EXPECT_DOUBLE_EQ(l1->cn0_dbhz, 42.0);
  EXPECT_EQ(l1->lli, 1);
  EXPECT_EQ(l1->ssi, 6);
  EXPECT_DOUBLE_EQ(g03.find('1', 'W')->code_m, 20200000.5);
  const SignalObs* l2 = g03.find('2', 'W');
  ASSERT_NE(l2, nullptr);
  EXPECT_DOUBLE_EQ(l2->code_m, 20200004.25);     // wrapped onto the second line
  EXPECT_DOUBLE_EQ(l2->phase_cyc, 82000002.75);
  EXPECT_EQ(l2->ssi, 5);
  const SatObs& g04 = e0.sats[3];  // no P code: 1W is absent, 2W has only phase
  EXPECT_EQ(g04.find('1', 'W'), nullptr);
  EXPECT_TRUE(std::isnan(g04.find('2', 'W')->code_m));
  const SatObs& r04 = e0.sats[13];
  EXPECT_DOUBLE_EQ(r04.find('2', 'P')->phase_cyc, 82000013.75);
  const ObsEpoch& e1 = data.epochs[1];
  EXPECT_EQ(e1.time, at(2019, 9, 1, 0, 1, 0.0));
  EXPECT_DOUBLE_EQ(e1.rx_clock_offset_s, -0.000012345);
  ASSERT_EQ(e1.sats.size(), 2u);
  EXPECT_DOUBLE_EQ(e1.sats[1].find('2', 'P')->phase_cyc, 83000001.5);
}

}  // namespace
}  // namespace canyon::gnss

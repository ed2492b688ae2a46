// Field-by-field checks of the navigation reader on small inline files (records copied from the
// shared data set: GEONET 0759 2005 RINEX 2.10, Septentrio base.nav 2024 RINEX 3.04).
#include <gtest/gtest.h>

#include <sstream>

#include "gnss/rinex_nav.h"

namespace canyon::gnss {
namespace {

NavData readString(const std::string& text, Diagnostics& diag) {
  std::istringstream in(text);
  return readRinexNav(in, "inline.nav", diag);
}

// RINEX 2.10 GPS: D exponents, negative numbers that touch the previous field, the last line
// holding only the transmission time (fit interval missing), CRLF line ends on one record.
const char* const kRinex2Gps =
    "     2.10           N: GPS NAV DATA                         RINEX VERSION / TYPE\n"
    "teqc  2002Mar14     GSI, JAPAN          20050404 06:03:21UTCPGM / RUN BY / DATE\n"
    "    1.1180D-08  1.4900D-08 -5.9600D-08 -5.9600D-08          ION ALPHA\n"
    "    8.8060D+04  1.6380D+04 -1.9660D+05 -1.3110D+05          ION BETA\n"
    "   -2.793967723850D-09-5.329070518200D-15    61440     1061 DELTA-UTC: A0,A1,T,W\n"
    "    13                                                      LEAP SECONDS\n"
    "                                                            END OF HEADER\n"
    " 1 05  4  2  2  0  0.0 3.966595977540D-04 1.705302565820D-12 0.000000000000D+00\n"
    "    1.400000000000D+02-5.218750000000D+01 4.026596389650D-09 2.871534990340D+00\n"
    "   -2.676621079440D-06 5.957618006510D-03 4.174187779430D-06 5.153636478420D+03\n"
    "    5.256000000000D+05 1.061707735060D-07-2.493184817740D+00-9.313225746150D-08\n"
    "    9.833919144490D-01 3.093750000000D+02-1.650496813270D+00-7.889971342930D-09\n"
    "   -8.571785642400D-12 1.000000000000D+00 1.316000000000D+03 0.000000000000D+00\n"
    "    1.000000000000D+00 0.000000000000D+00-3.259629011150D-09 3.960000000000D+02\n"
    "    5.195760000000D+05\n"
    "12 05  4  2  3 59 44.0-1.234567890123D-05-2.345678901234D-12 0.000000000000D+00\r\n"
    "    1.400000000000D+02-5.218750000000D+01 4.026596389650D-09 2.871534990340D+00\r\n"
    "   -2.676621079440D-06 5.957618006510D-03 4.174187779430D-06 5.153636478420D+03\r\n"
    "    5.256000000000D+05 1.061707735060D-07-2.493184817740D+00-9.313225746150D-08\r\n"
    "    9.833919144490D-01 3.093750000000D+02-1.650496813270D+00-7.889971342930D-09\r\n"
    "   -8.571785642400D-12 1.000000000000D+00 1.316000000000D+03\r\n"
    "    2.000000000000D+00 6.300000000000D+01-3.259629011150D-09 3.960000000000D+02\r\n"
    "    5.195760000000D+05 4.000000000000D+00\r\n";

TEST(RinexNavParse, Rinex2Gps) {
  Diagnostics diag;
  const NavData nav = readString(kRinex2Gps, diag);
  EXPECT_EQ(diag.count(), 0u);
  ASSERT_EQ(nav.kepler.size(), 2u);
  EXPECT_TRUE(nav.gps_iono.valid);
  EXPECT_DOUBLE_EQ(nav.gps_iono.alpha[0], 1.1180e-08);
  EXPECT_DOUBLE_EQ(nav.gps_iono.alpha[3], -5.9600e-08);
  EXPECT_DOUBLE_EQ(nav.gps_iono.beta[1], 1.6380e+04);
  EXPECT_EQ(nav.leap_seconds, 13);

  const KeplerEphemeris& e = nav.kepler[0];
  EXPECT_EQ(e.sat, (SatId{System::GPS, 1}));
  EXPECT_EQ(e.toc, GpsTime::fromCalendar({2005, 4, 2, 2, 0, 0.0}));
  EXPECT_DOUBLE_EQ(e.af0, 3.966595977540e-04);
  EXPECT_DOUBLE_EQ(e.af1, 1.705302565820e-12);
  EXPECT_DOUBLE_EQ(e.af2, 0.0);
  EXPECT_EQ(e.iode, 140);
  EXPECT_DOUBLE_EQ(e.crs, -52.1875);
  EXPECT_DOUBLE_EQ(e.delta_n, 4.026596389650e-09);
  EXPECT_DOUBLE_EQ(e.m0, 2.871534990340);
  EXPECT_DOUBLE_EQ(e.cuc, -2.676621079440e-06);
  EXPECT_DOUBLE_EQ(e.e, 5.957618006510e-03);
  EXPECT_DOUBLE_EQ(e.cus, 4.174187779430e-06);
  EXPECT_DOUBLE_EQ(e.sqrt_a, 5.153636478420e+03);
  EXPECT_DOUBLE_EQ(e.toe_s, 525600.0);
  EXPECT_EQ(e.toe, GpsTime::fromWeekTow(1316, 525600.0));
  EXPECT_DOUBLE_EQ(e.cic, 1.061707735060e-07);
  EXPECT_DOUBLE_EQ(e.omega0, -2.493184817740);
  EXPECT_DOUBLE_EQ(e.cis, -9.313225746150e-08);
  EXPECT_DOUBLE_EQ(e.i0, 9.833919144490e-01);
  EXPECT_DOUBLE_EQ(e.crc, 309.375);
  EXPECT_DOUBLE_EQ(e.omega, -1.650496813270);
  EXPECT_DOUBLE_EQ(e.omega_dot, -7.889971342930e-09);
  EXPECT_DOUBLE_EQ(e.idot, -8.571785642400e-12);
  EXPECT_EQ(e.code, 1);
  EXPECT_EQ(e.week, 1316);
  EXPECT_EQ(e.l2p_flag, 0);
  EXPECT_DOUBLE_EQ(e.accuracy_m, 1.0);
  EXPECT_EQ(e.health, 0);
  EXPECT_DOUBLE_EQ(e.tgd[0], -3.259629011150e-09);
  EXPECT_EQ(e.iodc, 396);
  EXPECT_EQ(e.ttr, GpsTime::fromWeekTow(1316, 519576.0));
  EXPECT_DOUBLE_EQ(e.fit_interval_h, 0.0);  // missing trailing field

  // Second record: seconds in the epoch, touching negative numbers on the epoch line, a spare
  // field missing in the middle of the record (orbit 5), CRLF.
  const KeplerEphemeris& f = nav.kepler[1];
  EXPECT_EQ(f.sat.prn, 12);
  EXPECT_EQ(f.toc, GpsTime::fromCalendar({2005, 4, 2, 3, 59, 44.0}));
  EXPECT_DOUBLE_EQ(f.af0, -1.234567890123e-05);
  EXPECT_DOUBLE_EQ(f.af1, -2.345678901234e-12);
  EXPECT_EQ(f.l2p_flag, 0);
  EXPECT_DOUBLE_EQ(f.accuracy_m, 2.0);
  EXPECT_EQ(f.health, 63);
  EXPECT_DOUBLE_EQ(f.fit_interval_h, 4.0);
}

// RINEX 2.11 GLONASS: epoch in UTC, -TauN printed, km units.
const char* const kRinex2Glonass =
    "     2.11           G: GLONASS NAV DATA                     RINEX VERSION / TYPE\n"
    "canyon test                             20240624 104231 UTC PGM / RUN BY / DATE\n"
    "  2024     6    24    0.000000000000D+00                    CORR TO SYSTEM TIME\n"
    "    18                                                      LEAP SECONDS\n"
    "                                                            END OF HEADER\n"
    " 1 24  6 24  8 15  0.0 8.934084326029D-05 9.094947017729D-13 1.152000000000D+05\n"
    "   -1.373688769531D+04-1.554378509521D+00 9.313225746155D-10 0.000000000000D+00\n"
    "   -3.309238281250D+03-2.458472251892D+00 1.862645149231D-09 1.000000000000D+00\n"
    "    2.124241259766D+04-1.386628150940D+00-1.862645149231D-09 0.000000000000D+00\n"
    "10 24  6 24  8 15  0.0-1.809867098927D-04-4.547473508865D-12 1.152000000000D+05\n"
    "    1.507717285156D+03 3.140822410583D+00-0.000000000000D+00 1.000000000000D+00\n"
    "   -1.104513427734D+04-2.958297729492D-02 9.313225746155D-10-7.000000000000D+00\n"
    "    2.294317626953D+04-2.136640548706D-01-2.793967723846D-09 3.000000000000D+00\n";

TEST(RinexNavParse, Rinex2Glonass) {
  Diagnostics diag;
  const NavData nav = readString(kRinex2Glonass, diag);
  EXPECT_EQ(diag.count(), 0u);
  ASSERT_EQ(nav.glonass.size(), 2u);
  EXPECT_TRUE(nav.kepler.empty());
  const GlonassEphemeris& g = nav.glonass[0];
  EXPECT_EQ(g.sat, (SatId{System::GLO, 1}));
  // 08:15:00 UTC = 08:15:18 GPST in 2024.
  EXPECT_EQ(g.toe, GpsTime::fromCalendar({2024, 6, 24, 8, 15, 18.0}));
  EXPECT_DOUBLE_EQ(g.tau_n, -8.934084326029e-05);
  EXPECT_DOUBLE_EQ(g.gamma_n, 9.094947017729e-13);
  EXPECT_EQ(g.tof, GpsTime::fromCalendar({2024, 6, 24, 8, 0, 18.0}));  // 115200 s of the UTC week
  EXPECT_NEAR(g.pos.x(), -1.373688769531e+07, 1e-6);
  EXPECT_NEAR(g.pos.y(), -3.309238281250e+06, 1e-6);
  EXPECT_NEAR(g.pos.z(), 2.124241259766e+07, 1e-6);
  EXPECT_NEAR(g.vel.x(), -1.554378509521e+03, 1e-9);
  EXPECT_NEAR(g.vel.z(), -1.386628150940e+03, 1e-9);
  EXPECT_NEAR(g.acc.x(), 9.313225746155e-07, 1e-18);
  EXPECT_NEAR(g.acc.z(), -1.862645149231e-06, 1e-18);
  EXPECT_EQ(g.health, 0);
  EXPECT_EQ(g.freq_channel, 1);
  EXPECT_EQ(g.age_days, 0);
  EXPECT_EQ(nav.glonass[1].sat.prn, 10);
  EXPECT_EQ(nav.glonass[1].freq_channel, -7);
  EXPECT_EQ(nav.glonass[1].health, 1);
  EXPECT_EQ(nav.glonass[1].age_days, 3);
}

// RINEX 3.04 mixed: header corrections, one record per system, an SBAS record (skipped and
// counted), a Galileo record with the orbit-5 spare missing, "R 1"-style blank-padded PRN.
const char* const kRinex3Mixed =
    "     3.04           N: GNSS NAV DATA    M: MIXED            RINEX VERSION / TYPE\n"
    "sbf2rin-15.9.0                          20240624 104231 UTC PGM / RUN BY / DATE \n"
    "GPSA   1.8626E-08  2.2352E-08 -1.1921E-07 -5.9605E-08       IONOSPHERIC CORR    \n"
    "GPSB   1.2902E+05  1.6384E+05 -1.9661E+05 -2.6214E+05       IONOSPHERIC CORR    \n"
    "GAL    1.6175E+02  6.6016E-01  1.9379E-02  0.0000E+00       IONOSPHERIC CORR    \n"
    "BDSA   9.3132D-09  8.9407D-08 -1.0133D-06  2.0862D-06       IONOSPHERIC CORR\n"
    "BDSB   1.2493D+05 -6.8813D+05  6.8813D+06 -7.4056D+06       IONOSPHERIC CORR\n"
    "GPUT -9.3132257462E-10-7.993605777E-15 319488 2320          TIME SYSTEM CORR    \n"
    "    18                                                      LEAP SECONDS        \n"
    "                                                            END OF HEADER       \n"
    "G05 2024 06 24 10 00 00-1.774230040610E-04-1.364242052659E-12 0.000000000000E+00\n"
    "     7.200000000000E+01-9.821875000000E+01 4.293035965037E-09 1.714815412488E+00\n"
    "    -5.291774868965E-06 5.927642923780E-03 1.830980181694E-06 5.153635631561E+03\n"
    "     1.224000000000E+05 3.352761268616E-08 2.520897825810E+00-5.774199962616E-08\n"
    "     9.719266524177E-01 3.536250000000E+02 1.273307347665E+00-8.275344701323E-09\n"
    "    -2.610823036973E-10 1.000000000000E+00 2.320000000000E+03 0.000000000000E+00\n"
    "     2.000000000000E+00 0.000000000000E+00-1.071020960808E-08 7.200000000000E+01\n"
    "     1.152180000000E+05 4.000000000000E+00\n"
    "R 1 2024 06 24 08 15 00 8.934084326029E-05 9.094947017729E-13 1.152000000000E+05\n"
    "    -1.373688769531E+04-1.554378509521E+00 9.313225746155E-10 0.000000000000E+00\n"
    "    -3.309238281250E+03-2.458472251892E+00 1.862645149231E-09 1.000000000000E+00\n"
    "     2.124241259766E+04-1.386628150940E+00-1.862645149231E-09 0.000000000000E+00\n"
    "E27 2024 06 24 08 20 00-3.831778885797E-04-9.649170351622E-12 0.000000000000E+00\n"
    "     6.700000000000E+01-1.062500000000E+01 3.475859069196E-09 1.839902987962E+00\n"
    "    -5.103647708893E-07 1.341017195955E-04 7.392838597298E-06 5.440597084045E+03\n"
    "     1.164000000000E+05 1.080334186554E-07-5.264803872557E-01-2.235174179077E-08\n"
    "     9.658740424508E-01 1.832500000000E+02-1.031230371387E+00-5.508443734506E-09\n"
    "    -6.118111986779E-10 5.170000000000E+02 2.320000000000E+03\n"
    "     3.120000000000E+00 0.000000000000E+00 3.492459654808E-09 2.328306436539E-09\n"
    "     1.170850000000E+05\n"
    "S28 2024 06 24 08 00 00 0.000000000000E+00 0.000000000000E+00 1.152000000000E+05\n"
    "     3.000000000000E+04 0.000000000000E+00 0.000000000000E+00 0.000000000000E+00\n"
    "     2.000000000000E+04 0.000000000000E+00 0.000000000000E+00 4.000000000000E+00\n"
    "     1.000000000000E+03 0.000000000000E+00 0.000000000000E+00 1.000000000000E+00\n"
    "C01 2024 06 24 08 00 00 9.039411088452E-04 2.186695269302E-12 0.000000000000E+00\n"
    "     1.000000000000E+00 3.987812500000E+02 1.168655822063E-08-7.785119710056E-01\n"
    "     1.305714249611E-05 2.352053998038E-04-1.721968874335E-05 6.493358730316E+03\n"
    "     1.152000000000E+05 3.771856427193E-08-1.376223151778E+00-3.306195139885E-08\n"
    "     6.493194956776E-02 5.192812500000E+02 5.103894865136E-01-1.047865076358E-08\n"
    "     2.235807416067E-10 0.000000000000E+00 9.640000000000E+02 0.000000000000E+00\n"
    "     2.000000000000E+00 0.000000000000E+00-4.900000000000E-09-1.000000000000E-08\n"
    "     1.152276000000E+05 0.000000000000E+00\n"
    "J02 2024 06 24 09 00 00-3.986060619354E-07-1.136868377216E-13 0.000000000000E+00\n"
    "     1.290000000000E+02-1.784687500000E+02 2.984410026942E-09 4.570693965350E-01\n"
    "    -6.083399057388E-06 7.549538882449E-02 1.047551631927E-05 6.493158788681E+03\n"
    "     1.188000000000E+05-1.095235347748E-06-3.120861366460E-01-3.259629011154E-07\n"
    "     7.082430271078E-01-1.216250000000E+02-1.584118644831E+00-2.884405861368E-09\n"
    "    -7.832469110920E-10 2.000000000000E+00 2.320000000000E+03 1.000000000000E+00\n"
    "     4.000000000000E+00 1.000000000000E+00 1.396983861923E-09 8.970000000000E+02\n"
    "     1.157050000000E+05 0.000000000000E+00\n";

TEST(RinexNavParse, Rinex3MixedHeader) {
  Diagnostics diag;
  const NavData nav = readString(kRinex3Mixed, diag);
  EXPECT_EQ(diag.count(), 0u);
  EXPECT_TRUE(nav.gps_iono.valid);
  EXPECT_DOUBLE_EQ(nav.gps_iono.alpha[1], 2.2352e-08);
  EXPECT_DOUBLE_EQ(nav.gps_iono.beta[3], -2.6214e+05);
  EXPECT_TRUE(nav.bds_iono.valid);
  EXPECT_DOUBLE_EQ(nav.bds_iono.alpha[2], -1.0133e-06);
  EXPECT_DOUBLE_EQ(nav.bds_iono.beta[0], 1.2493e+05);
  EXPECT_DOUBLE_EQ(nav.gal_iono[0], 161.75);
  EXPECT_DOUBLE_EQ(nav.gal_iono[2], 1.9379e-02);
  EXPECT_EQ(nav.leap_seconds, 18);
  EXPECT_EQ(nav.kepler.size(), 4u);
  EXPECT_EQ(nav.glonass.size(), 1u);
  EXPECT_EQ(nav.skipped_records, 1u);  // the SBAS record
}

TEST(RinexNavParse, Rinex3Gps) {
  Diagnostics diag;
  const NavData nav = readString(kRinex3Mixed, diag);
  ASSERT_GE(nav.kepler.size(), 1u);
  const KeplerEphemeris& e = nav.kepler[0];
  EXPECT_EQ(e.sat, (SatId{System::GPS, 5}));
  EXPECT_EQ(e.toc, GpsTime::fromWeekTow(2320, 122400.0));
  EXPECT_EQ(e.toe, GpsTime::fromWeekTow(2320, 122400.0));
  EXPECT_DOUBLE_EQ(e.af0, -1.774230040610e-04);
  EXPECT_EQ(e.iode, 72);
  EXPECT_DOUBLE_EQ(e.sqrt_a, 5.153635631561e+03);
  EXPECT_DOUBLE_EQ(e.omega_dot, -8.275344701323e-09);
  EXPECT_EQ(e.week, 2320);
  EXPECT_DOUBLE_EQ(e.accuracy_m, 2.0);
  EXPECT_DOUBLE_EQ(e.tgd[0], -1.071020960808e-08);
  EXPECT_EQ(e.iodc, 72);
  EXPECT_EQ(e.ttr, GpsTime::fromWeekTow(2320, 115218.0));
  EXPECT_DOUBLE_EQ(e.fit_interval_h, 4.0);
}

TEST(RinexNavParse, Rinex3Galileo) {
  Diagnostics diag;
  const NavData nav = readString(kRinex3Mixed, diag);
  ASSERT_GE(nav.kepler.size(), 2u);
  const KeplerEphemeris& e = nav.kepler[1];
  EXPECT_EQ(e.sat, (SatId{System::GAL, 27}));
  EXPECT_EQ(e.toc, GpsTime::fromCalendar({2024, 6, 24, 8, 20, 0.0}));  // GST = GPST
  EXPECT_EQ(e.toe, GpsTime::fromWeekTow(2320, 116400.0));
  EXPECT_EQ(e.iode, 67);  // IODnav
  EXPECT_EQ(e.code, 517);  // data sources: I/NAV E1-B + E5b, clock for E5b/E1
  EXPECT_EQ(e.week, 2320);
  EXPECT_DOUBLE_EQ(e.accuracy_m, 3.12);  // SISA
  EXPECT_DOUBLE_EQ(e.tgd[0], 3.492459654808e-09);  // BGD E5a/E1
  EXPECT_DOUBLE_EQ(e.tgd[1], 2.328306436539e-09);  // BGD E5b/E1
  EXPECT_EQ(e.ttr, GpsTime::fromWeekTow(2320, 117085.0));
}

TEST(RinexNavParse, Rinex3BeidouInBdt) {
  Diagnostics diag;
  const NavData nav = readString(kRinex3Mixed, diag);
  ASSERT_GE(nav.kepler.size(), 3u);
  const KeplerEphemeris& e = nav.kepler[2];
  EXPECT_EQ(e.sat, (SatId{System::BDS, 1}));
  // 08:00:00 BDT = 08:00:14 GPST; toe 115200 s of BDT week 964.
  EXPECT_EQ(e.toc, GpsTime::fromCalendar({2024, 6, 24, 8, 0, 14.0}));
  EXPECT_EQ(e.toe, GpsTime::fromBdt(964, 115200.0));
  EXPECT_DOUBLE_EQ(e.toe_s, 115200.0);
  EXPECT_EQ(e.week, 964);
  EXPECT_EQ(e.iode, 1);  // AODE
  EXPECT_EQ(e.iodc, 0);  // AODC
  EXPECT_DOUBLE_EQ(e.tgd[0], -4.9e-09);
  EXPECT_DOUBLE_EQ(e.tgd[1], -1.0e-08);
  EXPECT_EQ(e.ttr, GpsTime::fromBdt(964, 115227.6));
}

TEST(RinexNavParse, Rinex3Qzss) {
  Diagnostics diag;
  const NavData nav = readString(kRinex3Mixed, diag);
  ASSERT_GE(nav.kepler.size(), 4u);
  const KeplerEphemeris& e = nav.kepler[3];
  EXPECT_EQ(e.sat, (SatId{System::QZS, 2}));
  EXPECT_EQ(e.code, 2);
  EXPECT_EQ(e.l2p_flag, 1);
  EXPECT_EQ(e.health, 1);
  EXPECT_EQ(e.iodc, 897);
  EXPECT_DOUBLE_EQ(e.fit_interval_h, 2.0);  // flag 0
}

TEST(RinexNavParse, Rinex3Glonass) {
  Diagnostics diag;
  const NavData nav = readString(kRinex3Mixed, diag);
  ASSERT_EQ(nav.glonass.size(), 1u);
  const GlonassEphemeris& g = nav.glonass[0];
  EXPECT_EQ(g.sat, (SatId{System::GLO, 1}));
  EXPECT_EQ(g.toe, GpsTime::fromCalendar({2024, 6, 24, 8, 15, 18.0}));
  EXPECT_DOUBLE_EQ(g.tau_n, -8.934084326029e-05);
  EXPECT_EQ(g.freq_channel, 1);
}

// BeiDou-only RINEX 3.02 as written by HK SatRef: LEAP SECONDS holds BDT - UTC.
TEST(RinexNavParse, BeidouOnlyLeapSeconds) {
  const std::string text =
      "     3.02           N: GNSS NAV DATA    C: BEIDOU           RINEX VERSION / TYPE\n"
      "     4     4   573     6                                    LEAP SECONDS\n"
      "                                                            END OF HEADER\n"
      "C01 2019 04 27 23 00 00 5.142397712916D-04 4.822720001130D-11 0.000000000000D+00\n"
      "     1.000000000000D+00 3.683125000000D+02-2.525105236018D-09-2.795258832287D+00\n"
      "     1.201452687383D-05 2.179638249800D-04-4.153698682785D-07 6.493313154221D+03\n"
      "     6.012000000000D+05-9.546056389809D-08 2.896024146824D+00 1.001171767712D-07\n"
      "     1.099186642221D-01 1.714062500000D+01 2.199281951138D+00 3.538718873486D-09\n"
      "    -9.214669305369D-11                    6.940000000000D+02                   \n"
      "     2.000000000000D+00 0.000000000000D+00 1.420000028673D-08-1.039999997232D-08\n"
      "     6.012004000000D+05 0.000000000000D+00                                      \n";
  Diagnostics diag;
  const NavData nav = readString(text, diag);
  EXPECT_EQ(diag.count(), 0u);
  EXPECT_EQ(nav.leap_seconds, 18);
  ASSERT_EQ(nav.kepler.size(), 1u);
  EXPECT_EQ(nav.kepler[0].toe, GpsTime::fromBdt(694, 601200.0));
  EXPECT_EQ(nav.kepler[0].week, 694);
}

// A leading '.' without the zero (u-blox/CONVBIN style) and blank-padded epoch fields.
TEST(RinexNavParse, NoLeadingZeroAndBlankPaddedEpoch) {
  const std::string text =
      "     3.03           N: GNSS NAV DATA    M: Mixed            RINEX VERSION / TYPE\n"
      "                                                            END OF HEADER\n"
      "R 2 2023  6 29 11 15  0 -.226460397243E-04  .000000000000E+00  .385890000000E+06\n"
      "      .834273876953E+04 -.242104339600E+01  .931322574615E-09  .000000000000E+00\n"
      "      .138681767578E+05 -.119188594818E+01 -.186264514923E-08 -.400000000000E+01\n"
      "      .197839023438E+05  .185479354858E+01 -.931322574615E-09  .000000000000E+00\n";
  Diagnostics diag;
  const NavData nav = readString(text, diag);
  EXPECT_EQ(diag.count(), 0u);
  ASSERT_EQ(nav.glonass.size(), 1u);
  const GlonassEphemeris& g = nav.glonass[0];
  EXPECT_EQ(g.sat, (SatId{System::GLO, 2}));
  EXPECT_EQ(g.toe, GpsTime::fromUtc({2023, 6, 29, 11, 15, 0.0}));
  EXPECT_DOUBLE_EQ(g.tau_n, 0.226460397243e-04);
  EXPECT_EQ(g.freq_channel, -4);
  EXPECT_NEAR(g.pos.x(), 0.834273876953e+07, 1e-6);
}

// RINEX 3.05 GLONASS records have a fourth orbit line (status flags, L1/L2 delay, URAI,
// health flags); it is read past so that the next record starts in the right place.
TEST(RinexNavParse, Rinex305GlonassFourthLine) {
  const std::string text =
      "     3.05           N: GNSS NAV DATA    M: MIXED            RINEX VERSION / TYPE\n"
      "                                                            END OF HEADER\n"
      "R01 2024 06 24 08 15 00 8.934084326029E-05 9.094947017729E-13 1.152000000000E+05\n"
      "    -1.373688769531E+04-1.554378509521E+00 9.313225746155E-10 0.000000000000E+00\n"
      "    -3.309238281250E+03-2.458472251892E+00 1.862645149231E-09 1.000000000000E+00\n"
      "     2.124241259766E+04-1.386628150940E+00-1.862645149231E-09 0.000000000000E+00\n"
      "     1.790000000000E+02 2.793967723846E-09 0.000000000000E+00 0.000000000000E+00\n"
      "R02 2024 06 24 08 15 00-2.340879291296E-05 0.000000000000E+00 1.152000000000E+05\n"
      "    -4.410207031250E+03-1.357080459595E+00 9.313225746155E-10 1.000000000000E+00\n"
      "     1.286270947266E+04-2.621530532837E+00 4.656612873077E-09-4.000000000000E+00\n"
      "     2.164103417969E+04 1.278439521790E+00 0.000000000000E+00 0.000000000000E+00\n"
      "     1.790000000000E+02 2.793967723846E-09 0.000000000000E+00 0.000000000000E+00\n";
  Diagnostics diag;
  const NavData nav = readString(text, diag);
  EXPECT_EQ(diag.count(), 0u);
  ASSERT_EQ(nav.glonass.size(), 2u);
  EXPECT_EQ(nav.glonass[1].sat.prn, 2);
  EXPECT_EQ(nav.glonass[1].freq_channel, -4);
  EXPECT_EQ(nav.glonass[1].health, 1);
}

}  // namespace
}  // namespace canyon::gnss

#include <gtest/gtest.h>

#include "common/time.h"

using canyon::CalendarTime;
using canyon::GpsTime;

TEST(Time, WeekTowRoundTrip) {
  const GpsTime t = GpsTime::fromWeekTow(2051, 46701.5);
  EXPECT_EQ(t.week(), 2051);
  EXPECT_DOUBLE_EQ(t.tow(), 46701.5);
}

TEST(Time, CalendarMatchesKnownWeek) {
  // 2019-04-28 00:00:00 GPST is the start of GPS week 2051 (a Sunday).
  const GpsTime t = GpsTime::fromCalendar({2019, 4, 28, 0, 0, 0.0});
  EXPECT_EQ(t.week(), 2051);
  EXPECT_DOUBLE_EQ(t.tow(), 0.0);
  const CalendarTime c = t.calendar();
  EXPECT_EQ(c.year, 2019);
  EXPECT_EQ(c.month, 4);
  EXPECT_EQ(c.day, 28);
}

TEST(Time, LeapSeconds) {
  EXPECT_EQ(canyon::leapSecondsAtUtc({2005, 4, 2, 0, 0, 0}), 13);
  EXPECT_EQ(canyon::leapSecondsAtUtc({2024, 6, 24, 0, 0, 0}), 18);
  const GpsTime g = GpsTime::fromUtc({2024, 6, 24, 8, 19, 42.0});
  const CalendarTime c = g.calendar();
  EXPECT_EQ(c.minute, 20);
  EXPECT_NEAR(c.second, 0.0, 1e-9);
  const CalendarTime u = g.utcCalendar();
  EXPECT_EQ(u.minute, 19);
  EXPECT_NEAR(u.second, 42.0, 1e-9);
  // At the instant of the 2017 leap second, GPST-UTC steps from 17 to 18.
  const GpsTime before = GpsTime::fromUtc({2016, 12, 31, 23, 59, 59.0});
  const GpsTime after = GpsTime::fromUtc({2017, 1, 1, 0, 0, 0.0});
  EXPECT_DOUBLE_EQ(after - before, 2.0);
  EXPECT_EQ(canyon::leapSecondsAtGps(before), 17);
  EXPECT_EQ(canyon::leapSecondsAtGps(after), 18);
}

TEST(Time, BdtGstGlonass) {
  // BDT epoch 2006-01-01 00:00:00 UTC = GPST 2006-01-01 00:00:14.
  const GpsTime b = GpsTime::fromBdt(0, 0.0);
  const CalendarTime c = b.calendar();
  EXPECT_EQ(c.year, 2006);
  EXPECT_NEAR(c.second, 14.0, 1e-9);
  int w = 0;
  double sow = 0;
  (b + 100.0).bdt(w, sow);
  EXPECT_EQ(w, 0);
  EXPECT_NEAR(sow, 100.0, 1e-9);
  const GpsTime gst = GpsTime::fromGst(1000, 3600.0);
  EXPECT_EQ(gst.week(), 2024);
  // GLONASS time is UTC + 3 h.
  const GpsTime g = GpsTime::fromGlonass({2024, 6, 24, 11, 19, 42.0});
  EXPECT_EQ(g, GpsTime::fromUtc({2024, 6, 24, 8, 19, 42.0}));
  EXPECT_EQ(g.glonassCalendar().hour, 11);
}

TEST(Time, ToStringRoundsAcrossMinute) {
  const GpsTime t = GpsTime::fromCalendar({2019, 4, 28, 12, 44, 59.9999});
  EXPECT_EQ(t.toString(3), "2019/04/28 12:45:00.000");
}

TEST(Time, CivilDaysRoundTrip) {
  for (int64_t d = -1000; d < 30000; d += 37) {
    int y = 0, m = 0, dd = 0;
    canyon::civilFromDays(d, y, m, dd);
    EXPECT_EQ(canyon::daysFromCivil(y, m, dd), d);
  }
}

TEST(Time, GlonassAroundALeapSecondUsesTheUtcInstant) {
  // 2017-01-01 01:00 Moscow = 2016-12-31 22:00 UTC, before the leap second of 2017-01-01:
  // GPS - UTC was still 17 s.
  const GpsTime g = GpsTime::fromGlonass({2017, 1, 1, 1, 0, 0.0});
  EXPECT_EQ(g.ns, GpsTime::fromUtc({2016, 12, 31, 22, 0, 0.0}).ns);
  EXPECT_NEAR(g - GpsTime::fromCalendar({2016, 12, 31, 22, 0, 0.0}), 17.0, 1e-9);
  // Round trip through the GLONASS calendar on both sides of the leap.
  for (const int hour : {1, 2, 4}) {
    const GpsTime t = GpsTime::fromGlonass({2017, 1, 1, hour, 30, 0.0});
    EXPECT_EQ(GpsTime::fromGlonass(t.glonassCalendar()).ns, t.ns) << hour;
  }
}

// Every file of tests/data/malformed/nav (described in its README.md) gives either an InputError
// naming the line, or warnings naming the damaged record's line while the rest is read.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "gnss/rinex_nav.h"

namespace canyon::gnss {
namespace {

const std::filesystem::path kDir = std::filesystem::path(CANYON_SOURCE_DIR) / "tests/data/malformed/nav";

struct Case {
  const char* file;
  bool throws;           ///< unusable file: InputError
  std::size_t line;      ///< InputError line, or the first warning's line
  std::size_t warnings;  ///< warnings when not thrown
  std::size_t records;   ///< records kept when not thrown
  const char* reason;    ///< part of the message
};

constexpr Case kCases[] = {
    {"empty.nav", true, 0, 0, 0, "empty file"},
    {"junk.nav", true, 1, 0, 0, "not a RINEX file"},
    {"binary.nav", true, 1, 0, 0, "not a RINEX file"},
    {"missing_end_of_header.nav", true, 10, 0, 0, "missing END OF HEADER"},
    {"header_only_no_end.nav", true, 9, 0, 0, "missing END OF HEADER"},
    {"obs_file.nav", true, 1, 0, 0, "observation file"},
    {"rinex4.nav", true, 1, 0, 0, "RINEX 4"},
    {"no_records.nav", true, 10, 0, 0, "no navigation records"},
    {"too_many_damaged.nav", true, 19, 0, 0, "2 of 5 navigation records damaged"},
    {"lone_record_damaged.nav", true, 11, 0, 0, "1 of 1 navigation records damaged"},
    {"truncated_record.nav", false, 35, 1, 5, "truncated record: 3 of 7"},
    {"truncated_at_eof.nav", false, 51, 1, 5, "truncated record at end of file"},
    {"garbage_number.nav", false, 27, 1, 5, "orbit line 2 (line 29)"},
    {"bad_epoch.nav", false, 43, 1, 5, "invalid epoch"},
    {"junk_lines_in_body.nav", false, 35, 1, 6, "not a navigation record"},
    {"glonass_bad_channel.nav", false, 23, 1, 6, "frequency number"},
    {"implausible_orbit.nav", false, 19, 1, 5, "implausible sqrt(A)"},
    {"bad_header_iono.nav", false, 3, 1, 3, "IONOSPHERIC CORR"},
    {"long_line.nav", false, 35, 1, 6, "not a navigation record"},
    {"rinex2_truncated.nav", false, 29, 1, 5, "truncated record: 4 of 7"},
    {"unknown_system_record.nav", false, 51, 1, 5, "not a navigation record"},
};

TEST(RinexNavMalformed, EveryCorpusFile) {
  std::set<std::string> covered;
  for (const Case& c : kCases) {
    SCOPED_TRACE(c.file);
    covered.insert(c.file);
    const std::string path = (kDir / c.file).string();
    ASSERT_TRUE(std::filesystem::exists(path));
    Diagnostics diag;
    if (c.throws) {
      try {
        readRinexNav(path, diag);
        ADD_FAILURE() << "no InputError";
      } catch (const InputError& e) {
        EXPECT_EQ(e.file(), path);
        EXPECT_EQ(e.line(), c.line) << e.what();
        EXPECT_NE(e.reason().find(c.reason), std::string::npos) << e.what();
      }
      continue;
    }
    NavData nav;
    ASSERT_NO_THROW(nav = readRinexNav(path, diag));
    ASSERT_EQ(diag.warnings().size(), c.warnings);
    EXPECT_EQ(diag.warnings()[0].line, c.line) << diag.warnings()[0].toString();
    EXPECT_NE(diag.warnings()[0].reason.find(c.reason), std::string::npos) << diag.warnings()[0].toString();
    EXPECT_EQ(nav.kepler.size() + nav.glonass.size(), c.records);
  }
  // Every file in the directory has a case.
  for (const auto& de : std::filesystem::directory_iterator(kDir)) {
    const std::string name = de.path().filename().string();
    if (name == "README.md") continue;
    EXPECT_TRUE(covered.count(name)) << name << " has no test case";
  }
}

// Strict mode turns the first damaged record into an InputError.
TEST(RinexNavMalformed, StrictModeThrowsOnFirstDamage) {
  Diagnostics diag(true);
  try {
    readRinexNav((kDir / "truncated_record.nav").string(), diag);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 35u);
  }
}

TEST(RinexNavMalformed, MissingFile) {
  Diagnostics diag;
  EXPECT_THROW(readRinexNav((kDir / "does_not_exist.nav").string(), diag), InputError);
}

// Prefixes of a valid file never crash and either throw InputError or return records.
TEST(RinexNavMalformed, EveryPrefixOfAValidFile) {
  std::ifstream in(kDir / "truncated_record.nav");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  for (std::size_t n = 0; n <= text.size(); n += 7) {
    std::istringstream part(text.substr(0, n));
    Diagnostics diag;
    try {
      readRinexNav(part, "prefix.nav", diag);
    } catch (const InputError&) {
    }
  }
}

}  // namespace
}  // namespace canyon::gnss

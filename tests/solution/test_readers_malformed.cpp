// Damaged and wrong files: a clear InputError for unusable ones, a warning per damaged row
// otherwise, and never a crash.
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "solution/readers.h"
#include "test_helpers.h"

using namespace canyon;
using canyon::test::dataFile;

namespace {

std::string malformed(const std::string& name) { return dataFile("malformed/trajectory/" + name); }

// The InputError of reading `file` (fails the test if none is thrown).
InputError readError(const std::string& file) {
  Diagnostics diag;
  try {
    readTrajectory(file, diag);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << file << ": no InputError";
  return InputError(file, 0, "none");
}

}  // namespace

TEST(ReadersMalformed, EmptyAndBlankFiles) {
  EXPECT_EQ(readError(malformed("empty.pos")).reason(), "empty file");
  EXPECT_EQ(readError(malformed("blank_lines.csv")).reason(), "empty file");
}

TEST(ReadersMalformed, BinaryJunk) {
  const InputError e = readError(malformed("junk_binary.pos"));
  EXPECT_EQ(e.line(), 1u);
  EXPECT_NE(e.reason().find("binary"), std::string::npos) << e.what();
}

TEST(ReadersMalformed, UnrecognisedText) {
  const InputError e = readError(malformed("junk_text.txt"));
  EXPECT_EQ(e.line(), 1u);
  EXPECT_NE(e.reason().find("unrecognised"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("junk_text.txt:1:"), std::string::npos) << e.what();
}

TEST(ReadersMalformed, HeaderWithoutRows) {
  const InputError e = readError(malformed("header_only.pos"));
  EXPECT_NE(e.reason().find("no trajectory rows"), std::string::npos) << e.what();
}

TEST(ReadersMalformed, FewBadRowsWarnAndSkip) {
  Diagnostics diag;
  const auto t = readTrajectory(malformed("bad_rows_few.pos"), diag);
  EXPECT_EQ(t.size(), 9u);
  ASSERT_EQ(diag.warnings().size(), 1u);
  EXPECT_EQ(diag.warnings()[0].line, 10u);
  EXPECT_NE(diag.warnings()[0].reason.find("not a number"), std::string::npos) << diag.warnings()[0].toString();
}

TEST(ReadersMalformed, StrictModeTurnsTheWarningIntoAnError) {
  Diagnostics diag(true);
  try {
    readTrajectory(malformed("bad_rows_few.pos"), diag);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 10u);
  }
}

TEST(ReadersMalformed, TooManyBadRows) {
  const InputError e = readError(malformed("bad_rows_many.pos"));
  EXPECT_EQ(e.line(), 8u);  // the first damaged row
  EXPECT_NE(e.reason().find("3 of 10 rows damaged"), std::string::npos) << e.what();
}

TEST(ReadersMalformed, TruncatedLastLine) {
  Diagnostics diag;
  const auto t = readTrajectory(malformed("truncated_last_line.pos"), diag);
  EXPECT_EQ(t.size(), 10u);
  ASSERT_EQ(diag.warnings().size(), 1u);
  EXPECT_EQ(diag.warnings()[0].line, 16u);
}

TEST(ReadersMalformed, QualityOutOfRange) {
  Diagnostics diag;
  EXPECT_EQ(readTrajectory(malformed("bad_q.pos"), diag).size(), 9u);
  ASSERT_EQ(diag.warnings().size(), 1u);
  EXPECT_NE(diag.warnings()[0].reason.find("Q 9"), std::string::npos);
}

TEST(ReadersMalformed, TruthCsvProblems) {
  EXPECT_NE(readError(malformed("truth_no_position.csv")).reason().find("no position columns"), std::string::npos);
  Diagnostics diag;
  const auto t = readTrajectory(malformed("truth_bad_rows.csv"), diag);
  EXPECT_EQ(t.size(), 17u);
  ASSERT_EQ(diag.warnings().size(), 3u);
  EXPECT_EQ(diag.warnings()[0].line, 5u);
  EXPECT_EQ(diag.warnings()[1].line, 13u);
  EXPECT_EQ(diag.warnings()[2].line, 17u);
  EXPECT_NE(diag.warnings()[2].reason.find("quaternion"), std::string::npos);
}

TEST(ReadersMalformed, WeekTowCsvProblems) {
  Diagnostics diag;
  EXPECT_EQ(readTrajectory(malformed("weektow_bad_value.csv"), diag).size(), 9u);
  ASSERT_EQ(diag.warnings().size(), 1u);
  EXPECT_NE(diag.warnings()[0].reason.find("latitude"), std::string::npos);
  EXPECT_NE(readError(malformed("weektow_many_bad.csv")).reason().find("3 of 10"), std::string::npos);
}

TEST(ReadersMalformed, RandomBytesNeverCrash) {
  // Mutations of a valid file: every outcome is epochs, warnings or an InputError.
  const std::string good = canyon::test::readFile(malformed("bad_rows_few.pos"));
  std::mt19937 rng(42);
  for (int i = 0; i < 300; ++i) {
    std::string s = good;
    const int edits = 1 + static_cast<int>(rng() % 20);
    for (int k = 0; k < edits; ++k) s[rng() % s.size()] = static_cast<char>(rng() % 256);
    if (i % 3 == 0) s.resize(rng() % s.size());
    std::istringstream in(s);
    Diagnostics diag;
    try {
      readTrajectory(in, "fuzz.pos", diag);
    } catch (const InputError&) {
    }
  }
}

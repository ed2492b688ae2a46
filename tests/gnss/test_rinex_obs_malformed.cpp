// Every file of tests/data/malformed/obs (described in its README.md) gives either an InputError
// naming the line, or warnings naming the damaged epoch's line while the intact epochs are read.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "gnss/rinex_obs.h"

namespace canyon::gnss {
namespace {

namespace fs = std::filesystem;

const fs::path kDir = fs::path(CANYON_SOURCE_DIR) / "tests/data/malformed/obs";

struct Case {
  const char* file;
  bool throws;           ///< unusable file: InputError
  std::size_t line;      ///< InputError line, or the first warning's line
  std::size_t warnings;  ///< warnings when not thrown
  std::size_t epochs;    ///< epochs read when not thrown
  std::size_t sats;      ///< satellites in those epochs
  const char* reason;    ///< part of the message
};

constexpr Case kCases[] = {
    {"empty.obs", true, 0, 0, 0, 0, "empty file"},
    {"nav_file.obs", true, 1, 0, 0, 0, "navigation data"},
    {"binary_junk.obs", true, 1, 0, 0, 0, "binary data"},
    {"binary_in_header.obs", true, 2, 0, 0, 0, "binary data in the header"},
    {"text_junk.obs", true, 1, 0, 0, 0, "expected 'RINEX VERSION / TYPE'"},
    {"hatanaka.crx", true, 1, 0, 0, 0, "Hatanaka"},
    {"no_end_of_header.obs", true, 10, 0, 0, 0, "epoch record before END OF HEADER"},
    {"header_only_no_end.obs", true, 9, 0, 0, 0, "file ends before END OF HEADER"},
    {"no_obs_types.obs", true, 8, 0, 0, 0, "without 'SYS / # / OBS TYPES'"},
    {"obs_types_cut.obs", true, 6, 0, 0, 0, "system G expects 4 more types"},
    {"unknown_system_in_types.obs", true, 6, 0, 0, 0, "unknown satellite system 'X'"},
    {"bad_version.obs", true, 1, 0, 0, 0, "expected the RINEX version"},
    {"rinex1.obs", true, 1, 0, 0, 0, "not supported"},
    {"too_many_damaged.obs", true, 20, 0, 0, 0, "4 of 10 epochs damaged"},
    {"lone_epoch_damaged.obs", true, 11, 0, 0, 0, "1 of 1 epochs damaged"},
    {"bad_date.obs", false, 23, 1, 9, 27, "valid date"},
    {"bad_time.obs", false, 23, 1, 9, 27, "valid date"},
    {"garbage_number.obs", false, 29, 1, 9, 27, "F14.3 value"},
    {"negative_sat_count.obs", false, 31, 1, 9, 27, "satellite or record count"},
    {"huge_sat_count.obs", false, 31, 1, 9, 27, "impossible"},
    {"truncated_at_eof.obs", false, 47, 1, 9, 27,
     "file ends inside the epoch: expected 3 satellite lines, found 1"},
    {"truncated_mid_line.obs", false, 50, 1, 9, 27, "F14.3 value"},
    {"cut_short.obs", false, 27, 1, 9, 27, "cut short: expected 3 satellite lines, found 2"},
    {"too_many_sat_lines.obs", false, 30, 1, 10, 29, "expected an epoch line"},
    {"unknown_system.obs", false, 37, 1, 9, 27, "unknown satellite system 'X'"},
    {"shifted_columns.obs", false, 36, 1, 9, 27, "F14.3 value"},
    {"time_backwards.obs", false, 31, 1, 9, 27, "earlier than the previous epoch"},
    {"duplicate_epoch.obs", false, 31, 1, 9, 27, "a repeat of the previous epoch"},
    {"long_line.obs", false, 21, 1, 9, 27, "longer than 4096"},
    {"bad_flag.obs", false, 19, 1, 9, 27, "epoch flag 0-6"},
    {"sat_without_types.obs", false, 22, 1, 9, 27, "without SYS / # / OBS TYPES"},
    {"repeated_sat.obs", false, 21, 1, 9, 27, "listed twice"},
    {"bad_lli.obs", false, 20, 1, 9, 27, "LLI and SSI"},
    {"binary_in_data.obs", false, 40, 1, 9, 27, "F14.3 value"},
    {"junk_lines_between_epochs.obs", false, 31, 1, 10, 30, "expected an epoch line"},
    {"event_count_wrong.obs", false, 31, 1, 10, 30, "event record announces 3 header lines"},
    {"bad_header_position.obs", false, 4, 1, 10, 30, "APPROX POSITION XYZ"},
    {"blank_header_lines.obs", false, 0, 0, 10, 30, ""},
    {"crlf.obs", false, 0, 0, 10, 30, ""},
    {"v2_bad_date.o", false, 30, 1, 9, 27, "valid date"},
    {"v2_truncated_at_eof.o", false, 72, 1, 9, 27,
     "file ends inside the epoch: expected 6 observation lines, found 3"},
    {"v2_garbage_number.o", false, 47, 1, 9, 27, "F14.3 value"},
    {"v2_sat_list_cut.o", false, 45, 1, 9, 27, "expected the satellite list to continue (14 satellites)"},
    {"v2_too_many_sats.o", false, 44, 1, 9, 27, "impossible"},
    {"v2_unknown_system.o", false, 44, 1, 9, 27, "unknown satellite system 'X'"},
    {"v2_junk_lines.o", false, 30, 1, 10, 30, "expected an epoch line"},
    {"v2_missing_obs_line.o", false, 51, 1, 9, 27, "cut short: expected 6 observation lines, found 5"},
    {"v2_no_types.o", true, 7, 0, 0, 0, "without '# / TYPES OF OBSERV'"},
    {"v2_types_cut.o", true, 5, 0, 0, 0, "expected 3 more two-letter types"},
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.file; }

class RinexObsMalformed : public testing::TestWithParam<Case> {};

TEST_P(RinexObsMalformed, File) {
  const Case& c = GetParam();
  const std::string path = (kDir / c.file).string();
  ASSERT_TRUE(fs::exists(path)) << path;
  Diagnostics diag;
  if (c.throws) {
    try {
      readRinexObs(path, diag);
      ADD_FAILURE() << "no InputError";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), path);
      EXPECT_EQ(e.line(), c.line) << e.what();
      if (c.line > 0) {
        EXPECT_NE(std::string(e.what()).find(":" + std::to_string(c.line) + ":"), std::string::npos);
      }
      EXPECT_NE(e.reason().find(c.reason), std::string::npos) << e.what();
    }
    return;
  }
  ObsData d;
  ASSERT_NO_THROW(d = readRinexObs(path, diag));
  ASSERT_EQ(diag.warnings().size(), c.warnings);
  EXPECT_EQ(d.epochs.size(), c.epochs);
  std::size_t sats = 0;
  for (const auto& e : d.epochs) sats += e.sats.size();
  EXPECT_EQ(sats, c.sats);  // intact epochs are whole
  if (c.warnings == 0) return;
  const Warning& w = diag.warnings()[0];
  EXPECT_EQ(w.line, c.line) << w.toString();
  EXPECT_NE(w.reason.find(c.reason), std::string::npos) << w.toString();
  // --strict makes the same damage fatal.
  Diagnostics strict(true);
  EXPECT_THROW(readRinexObs(path, strict), InputError);
}

INSTANTIATE_TEST_SUITE_P(Corpus, RinexObsMalformed, testing::ValuesIn(kCases),
                         [](const testing::TestParamInfo<Case>& p) {
                           std::string n = p.param.file;
                           for (char& ch : n)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return n;
                         });

TEST(RinexObsMalformedCorpus, EveryFileHasACase) {
  std::set<std::string> covered;
  for (const Case& c : kCases) covered.insert(c.file);
  for (const auto& de : fs::directory_iterator(kDir)) {
    const std::string name = de.path().filename().string();
    if (name != "README.md") {
      EXPECT_TRUE(covered.count(name)) << name << " has no test case";
    }
  }
}

TEST(RinexObsMalformedCorpus, MissingFile) {
  Diagnostics diag;
  EXPECT_THROW(readRinexObs((kDir / "does-not-exist.obs").string(), diag), InputError);
}

// A file cut at any byte (a receiver losing power) is either unusable because the header is
// incomplete, or reads with at most one warning and every epoch before the cut.
TEST(RinexObsMalformedCorpus, EveryPrefixOfAValidFile) {
  for (const char* name : {"crlf.obs", "v2_junk_lines.o"}) {
    std::ifstream f(kDir / name, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    const std::size_t end_of_header = text.find("END OF HEADER");
    ASSERT_NE(end_of_header, std::string::npos);
    for (std::size_t n = 0; n < text.size(); ++n) {
      std::istringstream in(text.substr(0, n));
      Diagnostics diag;
      try {
        const ObsData d = readRinexObs(in, name, diag);
        EXPECT_GT(n, end_of_header) << n;
        EXPECT_LE(diag.count(), 2u) << n;  // the cut epoch, and junk lines in the v2 file
      } catch (const InputError& e) {
        // Unusable only while the header is incomplete, or when the cut leaves one damaged epoch
        // and no intact one.
        if (n > end_of_header + 20) {
          EXPECT_NE(e.reason().find("1 of 1 epochs"), std::string::npos) << n << e.what();
        }
      }
    }
  }
}

}  // namespace
}  // namespace canyon::gnss

// Fixed-column helpers of rinex_common.h.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "gnss/rinex_common.h"

namespace canyon::gnss {
namespace {

TEST(RinexFields, FieldNeverReadsPastTheLine) {
  EXPECT_EQ(field("abcdef", 2, 3), "cde");
  EXPECT_EQ(field("abcdef", 4, 10), "ef");
  EXPECT_EQ(field("abcdef", 6, 1), "");
  EXPECT_EQ(field("abcdef", 1000, 5), "");
  EXPECT_EQ(field("", 0, 5), "");
  EXPECT_EQ(trim("  a b \t"), "a b");
  EXPECT_TRUE(isBlank("   "));
  EXPECT_EQ(headerLabel(std::string(60, ' ') + "END OF HEADER   "), "END OF HEADER");
}

TEST(RinexFields, ParseDouble) {
  double v = 0.0;
  EXPECT_EQ(parseDouble("   1.5D-03", 0, 10, v), FieldStatus::kValue);
  EXPECT_DOUBLE_EQ(v, 1.5e-3);
  EXPECT_EQ(parseDouble(" -.25E+2", 0, 8, v), FieldStatus::kValue);
  EXPECT_DOUBLE_EQ(v, -25.0);
  EXPECT_EQ(parseDouble("+12", 0, 3, v), FieldStatus::kValue);
  EXPECT_DOUBLE_EQ(v, 12.0);
  EXPECT_EQ(parseDouble("x  0.1234567890123456789", 1, 30, v), FieldStatus::kValue);
  EXPECT_DOUBLE_EQ(v, 0.1234567890123456789);
  EXPECT_EQ(parseDouble("3.0", 0, 3, v), FieldStatus::kValue);
  EXPECT_DOUBLE_EQ(v, 3.0);
  v = 7.0;
  for (const char* bad :
       {"nan", "inf", "1.2.3", "1 2", "--1", "1e", "1e+", "E5", ".", "-", "**********", "1x"})
    EXPECT_EQ(parseDouble(bad, 0, 20, v), FieldStatus::kBad) << bad;
  EXPECT_EQ(parseDouble("1e999", 0, 5, v), FieldStatus::kBad);
  EXPECT_EQ(v, 7.0);  // untouched on failure
  EXPECT_EQ(parseDouble("    ", 0, 4, v), FieldStatus::kBlank);
  EXPECT_EQ(parseDouble("12", 5, 4, v), FieldStatus::kBlank);
  EXPECT_FALSE(parseDouble("  ", 0, 2).has_value());
  EXPECT_FALSE(parseDouble("ab", 0, 2).has_value());
  EXPECT_DOUBLE_EQ(*parseDouble(" 4.5", 0, 4), 4.5);
}

TEST(RinexFields, ParseInt) {
  int v = 0;
  EXPECT_EQ(parseInt("  -12", 0, 5, v), FieldStatus::kValue);
  EXPECT_EQ(v, -12);
  EXPECT_EQ(parseInt(" 7 ", 0, 3, v), FieldStatus::kValue);
  EXPECT_EQ(v, 7);
  for (const char* bad : {"1.0", "1 2", "+", "12345678901", "a"})
    EXPECT_EQ(parseInt(bad, 0, 20, v), FieldStatus::kBad) << bad;
  EXPECT_EQ(parseInt("", 0, 3, v), FieldStatus::kBlank);
  EXPECT_EQ(*parseInt("x42", 1, 2), 42);
}

TEST(RinexFields, ParseFixedWantsTheExactLayout) {
  double v = 0.0;
  EXPECT_EQ(parseFixed("  21600712.022", 0, 14, 3, v), FieldStatus::kValue);
  EXPECT_DOUBLE_EQ(v, 21600712.022);
  EXPECT_EQ(parseFixed("     -1234.567", 0, 14, 3, v), FieldStatus::kValue);
  EXPECT_DOUBLE_EQ(v, -1234.567);
  EXPECT_EQ(parseFixed("         -.125", 0, 14, 3, v), FieldStatus::kValue);
  EXPECT_DOUBLE_EQ(v, -0.125);
  EXPECT_EQ(parseFixed("9999999999.999", 0, 14, 3, v), FieldStatus::kValue);
  EXPECT_DOUBLE_EQ(v, 9999999999.999);
  EXPECT_EQ(parseFixed("              ", 0, 14, 3, v), FieldStatus::kBlank);
  EXPECT_EQ(parseFixed("", 0, 14, 3, v), FieldStatus::kBlank);
  // Shifted by a column, cut short by the end of the line, or not a number at all.
  for (const char* bad : {"   21600712.02", " 21600712.0223", "  21600712", "  2160 712.022",
                          "  21600712.0x2", "   -  1234.567", "**************", "          .   "})
    EXPECT_EQ(parseFixed(bad, 0, 14, 3, v), FieldStatus::kBad) << bad;
}

TEST(RinexFields, PrintableHidesControlBytes) {
  EXPECT_EQ(printable(std::string("a\0b\x7f", 4)), "a?b?");
  EXPECT_EQ(printable("abcdef", 3), "abc...");
}

std::vector<std::string> readAll(const std::string& text, std::size_t max_len,
                                 std::vector<bool>* clipped = nullptr) {
  std::istringstream in(text);
  LineReader r(in, max_len);
  std::vector<std::string> out;
  std::string_view line;
  while (r.next(line)) {
    out.emplace_back(line);
    EXPECT_EQ(r.lineNumber(), out.size());
    if (clipped) clipped->push_back(r.clipped());
  }
  return out;
}

TEST(LineReader, AllLineEndings) {
  EXPECT_EQ(readAll("a\nb\r\nc\rd", 100), (std::vector<std::string>{"a", "b", "c", "d"}));
  EXPECT_EQ(readAll("a\n\nb\n", 100), (std::vector<std::string>{"a", "", "b"}));
  EXPECT_EQ(readAll("", 100), std::vector<std::string>{});
  EXPECT_EQ(readAll("\r\r\n", 100), (std::vector<std::string>{"", ""}));
}

TEST(LineReader, ClipsLongLinesAcrossChunks) {
  // Longer than the reader's 64 KiB chunk, so the line spans several refills.
  const std::string big(200000, 'x');
  std::vector<bool> clipped;
  const auto lines = readAll("ab\n" + big + "\r\ncd", 10, &clipped);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[1], std::string(10, 'x'));
  EXPECT_EQ(lines[2], "cd");
  EXPECT_EQ(clipped, (std::vector<bool>{false, true, false}));
  EXPECT_EQ(readAll(big, 1 << 20)[0].size(), big.size());
}

TEST(LineReader, UngetAndControlBytes) {
  std::istringstream in(std::string("one\ntw\0o\nthree", 14));
  LineReader r(in, 100);
  std::string_view line;
  ASSERT_TRUE(r.next(line));
  EXPECT_FALSE(r.hasControlBytes());
  ASSERT_TRUE(r.next(line));
  EXPECT_TRUE(r.hasControlBytes());
  r.unget();
  EXPECT_EQ(r.lineNumber(), 1u);
  ASSERT_TRUE(r.next(line));
  EXPECT_EQ(line.size(), 4u);
  EXPECT_EQ(r.lineNumber(), 2u);
  ASSERT_TRUE(r.next(line));
  EXPECT_EQ(line, "three");
  EXPECT_FALSE(r.next(line));
}

}  // namespace
}  // namespace canyon::gnss

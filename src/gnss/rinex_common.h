#pragma once
// Fixed-column text helpers shared by the RINEX readers.
//
// RINEX records are Fortran fixed-format lines: a field is a column range, blank means "absent",
// and writers may omit trailing blanks, so a field can lie partly or wholly past the end of the
// line. These helpers never read outside the line, never allocate, and tell a blank field from
// one holding garbage, so that a reader can skip damage with a message instead of misreading it.
// Both the observation reader and the navigation reader (through nav_fields.h) use them.
#include <cstddef>
#include <cstdint>
#include <istream>
#include <optional>
#include <string>
#include <string_view>

namespace canyon::gnss {

/// '0'-'9' only (std::isdigit takes an int and depends on the locale).
inline bool isDigit(char c) { return c >= '0' && c <= '9'; }

/// Outcome of reading one field.
enum class FieldStatus : uint8_t { kValue, kBlank, kBad };

/// Columns [col, col + width) of `line` (0-based), clipped to the line; empty past its end.
std::string_view field(std::string_view line, std::size_t col, std::size_t width);
std::string_view trim(std::string_view s);
bool isBlank(std::string_view s);

/// A number in Fortran I/F/E/D form: optional sign, digits, point, exponent with E or D
/// ("-1.5D-03"). Blank fields give kBlank; anything that is not wholly a finite number
/// ("nan", "1.2.3", inner blanks, "****" overflow marks) gives kBad and leaves `out` unchanged.
FieldStatus parseDouble(std::string_view line, std::size_t col, std::size_t width, double& out);
/// An integer (I format): optional sign and at most 9 digits.
FieldStatus parseInt(std::string_view line, std::size_t col, std::size_t width, int& out);
/// A value exactly as Fortran Fw.d writes it: right-aligned, `decimals` digits after a point at
/// its place (the leading zero may be missing: "-.125"). Stricter than parseDouble so that a
/// record shifted by a column is reported instead of read with wrong values. No exponent.
FieldStatus parseFixed(std::string_view line, std::size_t col, std::size_t width, int decimals, double& out);

/// Value of a field that must hold a number: nullopt when blank or garbage.
std::optional<double> parseDouble(std::string_view line, std::size_t col, std::size_t width);
std::optional<int> parseInt(std::string_view line, std::size_t col, std::size_t width);

/// RINEX header label: columns 61-80, trimmed.
std::string_view headerLabel(std::string_view line);

/// `s` made safe to quote in a message: at most `max_len` characters, non-printable bytes as '?'.
std::string printable(std::string_view s, std::size_t max_len = 24);

/// Reads lines with a bound on their length, for input that may be hostile. Accepts "\n",
/// "\r\n" and lone "\r" endings. A longer line is cut at `max_len` (clipped() tells) and the
/// rest of it discarded, so memory stays bounded whatever the input.
class LineReader {
 public:
  LineReader(std::istream& in, std::size_t max_len);

  /// The next line without its ending; false at the end of input. The view is valid until the
  /// next call.
  bool next(std::string_view& line);
  /// Makes the next call return the line last returned again (one level of push-back).
  void unget();
  /// 1-based number of the line last returned.
  std::size_t lineNumber() const { return line_no_; }
  bool clipped() const { return clipped_; }
  /// True if the line last returned holds a NUL or another control byte (binary data).
  bool hasControlBytes() const;

 private:
  int get();  // next byte or -1 at the end

  std::streambuf* buf_;
  std::size_t max_len_;
  std::string line_;
  std::size_t line_no_ = 0;
  bool clipped_ = false;
  bool pushed_back_ = false;
  bool eof_ = false;
  char chunk_[1 << 16];
  std::size_t chunk_pos_ = 0, chunk_len_ = 0;
};

}  // namespace canyon::gnss

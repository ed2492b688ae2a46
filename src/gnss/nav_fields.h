#pragma once
// Fixed-column helpers for the RINEX navigation reader and writer (kept apart from the
// observation reader's helpers so that the two readers can change independently).
//
// RINEX fields are fixed-width Fortran fields: numbers may touch ("-1.2D-05-2.3D-07"), use 'D'
// as the exponent letter, omit the leading zero (" .89E-04"), or be blank (unknown -> 0).
#include <cstddef>
#include <istream>
#include <string>
#include <string_view>

namespace canyon::gnss::nav {

/// Reads lines with bounded memory: each line is cut at kMaxLine characters (the rest is
/// discarded), '\r' is dropped, and one line can be pushed back.
class LineReader {
 public:
  static constexpr std::size_t kMaxLine = 512;

  explicit LineReader(std::istream& in) : in_(in) {}
  /// Next line into `line`; false at end of input.
  bool next(std::string& line);
  /// The next call of next() returns the last line again.
  void unget() { held_ = true; }
  /// 1-based number of the last line returned.
  std::size_t lineNo() const { return line_no_; }

 private:
  std::istream& in_;
  std::string last_;
  bool held_ = false;
  bool eof_ = false;
  std::size_t line_no_ = 0;
};

/// Characters [start, start+width) of a line; shorter or empty when the line ends earlier.
std::string_view field(std::string_view line, std::size_t start, std::size_t width);
std::string_view trim(std::string_view s);
bool isBlank(std::string_view s);

/// A real number in Fortran E/D notation. Blank -> 0 and true. False for anything that is not
/// one finite number filling the trimmed field.
bool parseReal(std::string_view f, double& out);
/// An integer (optional sign, at most 9 digits). Blank -> false unless blank_ok (then 0).
bool parseInt(std::string_view f, int& out, bool blank_ok = false);
/// A real that must hold an integer value within +-1e9 (IODE, week, health as printed in
/// RINEX); rounds to the nearest integer. False when out of range.
bool realToInt(double x, int& out);

/// Label of a header line (columns 61-80, trailing blanks removed).
std::string_view headerLabel(std::string_view line);

}  // namespace canyon::gnss::nav

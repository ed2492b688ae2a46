#pragma once
// What the RINEX navigation reader reads differently from the observation reader. The column
// helpers themselves (field, trim, isBlank, the number grammar) are those of rinex_common.h;
// this adds the navigation reader's line reader and its conventions on top of them.
//
// RINEX fields are fixed-width Fortran fields: numbers may touch ("-1.2D-05-2.3D-07"), use 'D'
// as the exponent letter, omit the leading zero (" .89E-04"), or be blank (unknown -> 0).
#include <cstddef>
#include <istream>
#include <string>
#include <string_view>

#include "gnss/rinex_common.h"

namespace canyon::gnss::nav {

/// Reads lines with bounded memory: each line is cut at kMaxLine characters (the rest is
/// discarded), '\r' is dropped, and one line can be pushed back. Unlike gnss::LineReader, a
/// '\r' is dropped wherever it stands and never ends a line.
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

/// A real number in Fortran E/D notation (gnss::parseDouble). Blank -> 0 and true. False (and
/// 0) for anything that is not one finite number filling the trimmed field; leading '+' signs
/// are skipped however many there are.
bool parseReal(std::string_view f, double& out);
/// An integer (gnss::parseInt: optional sign, at most 9 digits). Blank -> false unless
/// blank_ok; `out` is 0 whenever the result is not a value.
bool parseInt(std::string_view f, int& out, bool blank_ok = false);
/// A real that must hold an integer value within +-1e9 (IODE, week, health as printed in
/// RINEX); rounds to the nearest integer. False when out of range.
bool realToInt(double x, int& out);

/// Label of a header line: from column 61 to the end of the line, trimmed. (gnss::headerLabel
/// stops at column 80; the navigation reader has always taken the rest of the line.)
std::string_view headerLabel(std::string_view line);

}  // namespace canyon::gnss::nav

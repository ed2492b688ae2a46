#pragma once
// Internal to the solution module: locale-independent parsing of text fields, the lines of a
// file, and the bookkeeping of damaged rows that every trajectory reader shares.
#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/diagnostics.h"

namespace canyon::detail {

struct TextLine {
  std::size_t number = 0;  ///< 1-based
  std::string text;        ///< without the line terminator
};

/// All lines of a stream; "\r\n" and "\n" both end a line.
std::vector<TextLine> readLines(std::istream& in);

std::string_view trim(std::string_view s);
/// Fields between `sep`, trimmed, empty ones kept ("a,,b" gives three).
std::vector<std::string_view> splitFields(std::string_view s, char sep);
/// Tokens separated by any run of spaces, tabs or commas (empty ones dropped).
std::vector<std::string_view> splitTokens(std::string_view s);

/// A whole token as a finite number; nullopt for anything else ("1.5x", "nan", "").
std::optional<double> parseDouble(std::string_view s);
std::optional<int64_t> parseInt(std::string_view s);
/// true if the text holds bytes that no text trajectory has (NUL, other control characters).
bool looksBinary(std::string_view s);

/// Counts intact and damaged rows of one file and applies the damage policy of readers.h.
class RowTally {
 public:
  RowTally(std::string file, Diagnostics& diag) : file_(std::move(file)), diag_(diag) {}
  void good() { ++good_; }
  /// Warns (throws in strict mode) and counts the row as damaged.
  void bad(std::size_t line, const std::string& reason);
  /// Throws InputError if no row was intact or more than 20 % were damaged.
  void finish(std::size_t last_line) const;

 private:
  std::string file_;
  Diagnostics& diag_;
  std::size_t good_ = 0, bad_ = 0, first_bad_ = 0;
  std::string first_reason_;
};

}  // namespace canyon::detail

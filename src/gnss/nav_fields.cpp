#include "gnss/nav_fields.h"

#include <algorithm>
#include <cmath>

namespace canyon::gnss::nav {

bool LineReader::next(std::string& line) {
  if (held_) {
    held_ = false;
    line = last_;  // unget() is only called after a successful next()
    return true;
  }
  last_.clear();
  std::streambuf* sb = in_.rdbuf();
  if (eof_ || sb == nullptr) {
    eof_ = true;
    return false;
  }
  bool any = false;
  for (;;) {
    const int c = sb->sbumpc();
    if (c == std::char_traits<char>::eof()) {
      eof_ = true;
      break;
    }
    any = true;
    if (c == '\n') break;
    if (c == '\r') continue;
    // Keep at most kMaxLine characters: longer lines are junk in a RINEX file anyway.
    if (last_.size() < kMaxLine) last_.push_back(static_cast<char>(c));
  }
  if (!any) return false;
  ++line_no_;
  line = last_;
  return true;
}

bool parseReal(std::string_view f, double& out) {
  f = trim(f);
  out = 0.0;
  if (f.empty()) return true;
  if (f.size() >= 40) return false;  // longer than any navigation field
  // Skip the leading '+' signs; what follows must be a number by itself, sign and all.
  const std::string_view s = f.substr(std::min(f.find_first_not_of('+'), f.size()));
  if (s.empty() || s.front() == ' ' || s.front() == '\t') return false;
  return gnss::parseDouble(s, 0, s.size(), out) == FieldStatus::kValue;
}

bool parseInt(std::string_view f, int& out, bool blank_ok) {
  out = 0;
  const FieldStatus st = gnss::parseInt(f, 0, f.size(), out);
  return st == FieldStatus::kValue || (st == FieldStatus::kBlank && blank_ok);
}

bool realToInt(double x, int& out) {
  if (!(std::fabs(x) <= 1e9)) return false;
  out = static_cast<int>(std::lround(x));
  return true;
}

std::string_view headerLabel(std::string_view line) { return trim(field(line, 60, std::string_view::npos)); }

}  // namespace canyon::gnss::nav

#include "gnss/nav_fields.h"

#include <array>
#include <charconv>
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

std::string_view field(std::string_view line, std::size_t start, std::size_t width) {
  if (start >= line.size()) return {};
  return line.substr(start, width);
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

bool isBlank(std::string_view s) { return trim(s).empty(); }

bool parseReal(std::string_view f, double& out) {
  f = trim(f);
  out = 0.0;
  if (f.empty()) return true;
  std::array<char, 40> buf{};
  if (f.size() >= buf.size()) return false;
  std::size_t n = 0;
  for (char c : f) {
    // Fortran writes the exponent as D; from_chars wants E. A '+' is only valid after the
    // exponent letter or as the leading sign (dropped, from_chars rejects it).
    if (c == 'D' || c == 'd') c = 'E';
    if (c == '+' && n == 0) continue;
    if (!((c >= '0' && c <= '9') || c == '.' || c == '-' || c == '+' || c == 'E' || c == 'e'))
      return false;
    buf[n++] = c;
  }
  if (n == 0) return false;
  double v = 0.0;
  const auto res = std::from_chars(buf.data(), buf.data() + n, v, std::chars_format::general);
  if (res.ec != std::errc() || res.ptr != buf.data() + n || !std::isfinite(v)) return false;
  out = v;
  return true;
}

bool parseInt(std::string_view f, int& out, bool blank_ok) {
  f = trim(f);
  out = 0;
  if (f.empty()) return blank_ok;
  bool neg = false;
  if (f.front() == '-' || f.front() == '+') {
    neg = f.front() == '-';
    f.remove_prefix(1);
  }
  if (f.empty() || f.size() > 9) return false;
  int v = 0;
  for (char c : f) {
    if (c < '0' || c > '9') return false;
    v = v * 10 + (c - '0');
  }
  out = neg ? -v : v;
  return true;
}

bool realToInt(double x, int& out) {
  if (!(std::fabs(x) <= 1e9)) return false;
  out = static_cast<int>(std::lround(x));
  return true;
}

std::string_view headerLabel(std::string_view line) {
  if (line.size() <= 60) return {};
  return trim(line.substr(60));
}

}  // namespace canyon::gnss::nav

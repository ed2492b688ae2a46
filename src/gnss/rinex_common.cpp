#include "gnss/rinex_common.h"

#include <array>
#include <charconv>
#include <cmath>

namespace canyon::gnss {
namespace {

constexpr std::array<double, 16> kPow10{1e0, 1e1, 1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                        1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15};
// Up to 15 decimal digits fit a double's 53-bit mantissa exactly, so mantissa / 10^k is the
// correctly rounded value, the same strtod would give, at a fraction of its cost.
constexpr int kExactDigits = 15;

// Slow path for what the fast paths leave: exponents, long mantissas. `s` is already checked
// against the grammar, so from_chars sees no "inf"/"nan" and no leading '+'.
FieldStatus convert(std::string_view s, double& out) {
  char buf[64];
  if (s.size() >= sizeof buf) return FieldStatus::kBad;
  std::size_t n = 0;
  for (char c : s) buf[n++] = (c == 'D' || c == 'd') ? 'e' : c;
  double v = 0.0;
  const auto [end, ec] = std::from_chars(buf, buf + n, v);
  if (ec != std::errc() || end != buf + n || !std::isfinite(v)) return FieldStatus::kBad;
  out = v;
  return FieldStatus::kValue;
}

// `s` with a sign of `sign_len` characters in front of an unsigned number.
FieldStatus convertSigned(std::string_view s, std::size_t sign_len, double& out) {
  double v = 0.0;
  if (convert(s.substr(sign_len), v) != FieldStatus::kValue) return FieldStatus::kBad;
  out = s[0] == '-' ? -v : v;
  return FieldStatus::kValue;
}

}  // namespace

std::string_view field(std::string_view line, std::size_t col, std::size_t width) {
  if (col >= line.size()) return {};
  return line.substr(col, width);
}

std::string_view trim(std::string_view s) {
  std::size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t')) --e;
  return s.substr(b, e - b);
}

bool isBlank(std::string_view s) { return trim(s).empty(); }

FieldStatus parseDouble(std::string_view line, std::size_t col, std::size_t width, double& out) {
  const std::string_view s = trim(field(line, col, width));
  if (s.empty()) return FieldStatus::kBlank;
  const std::size_t sign_len = (s[0] == '+' || s[0] == '-') ? 1 : 0;
  const bool neg = s[0] == '-';
  std::size_t i = sign_len;
  int64_t mant = 0;
  int digits = 0, decimals = 0;
  bool point = false;
  for (; i < s.size(); ++i) {
    const char c = s[i];
    if (isDigit(c)) {
      if (digits < 18) mant = mant * 10 + (c - '0');
      ++digits;
      if (point) ++decimals;
    } else if (c == '.' && !point) {
      point = true;
    } else {
      break;
    }
  }
  if (digits == 0) return FieldStatus::kBad;
  if (i == s.size()) {
    if (digits > kExactDigits) return convertSigned(s, sign_len, out);
    const double v = static_cast<double>(mant) / kPow10[decimals];
    out = neg ? -v : v;
    return FieldStatus::kValue;
  }
  // Exponent: E/D, optional sign, at least one digit, then the end.
  const char e = s[i];
  if (e != 'E' && e != 'e' && e != 'D' && e != 'd') return FieldStatus::kBad;
  std::size_t j = i + 1;
  if (j < s.size() && (s[j] == '+' || s[j] == '-')) ++j;
  if (j == s.size()) return FieldStatus::kBad;
  for (; j < s.size(); ++j)
    if (!isDigit(s[j])) return FieldStatus::kBad;
  return convertSigned(s, sign_len, out);
}

FieldStatus parseInt(std::string_view line, std::size_t col, std::size_t width, int& out) {
  const std::string_view s = trim(field(line, col, width));
  if (s.empty()) return FieldStatus::kBlank;
  std::size_t i = 0;
  bool neg = false;
  if (s[0] == '+' || s[0] == '-') neg = s[i++] == '-';
  if (i == s.size() || s.size() - i > 9) return FieldStatus::kBad;
  int v = 0;
  for (; i < s.size(); ++i) {
    if (!isDigit(s[i])) return FieldStatus::kBad;
    v = v * 10 + (s[i] - '0');
  }
  out = neg ? -v : v;
  return FieldStatus::kValue;
}

FieldStatus parseFixed(std::string_view line, std::size_t col, std::size_t width, int decimals, double& out) {
  const std::string_view f = field(line, col, width);
  if (isBlank(f)) return FieldStatus::kBlank;
  const auto d = static_cast<std::size_t>(decimals);
  // Right-aligned: the line must not end inside the field, and the point sits at width-d-1.
  if (decimals < 0 || f.size() != width || width < d + 2) return FieldStatus::kBad;
  const std::size_t point = width - d - 1;
  if (f[point] != '.') return FieldStatus::kBad;
  std::size_t i = 0;
  while (i < point && f[i] == ' ') ++i;
  bool neg = false;
  if (i < point && (f[i] == '-' || f[i] == '+')) neg = f[i++] == '-';
  int64_t mant = 0;
  int digits = 0;
  for (; i < point; ++i, ++digits) {
    if (!isDigit(f[i])) return FieldStatus::kBad;
    mant = mant * 10 + (f[i] - '0');
  }
  for (i = point + 1; i < width; ++i, ++digits) {
    if (!isDigit(f[i])) return FieldStatus::kBad;
    mant = mant * 10 + (f[i] - '0');
  }
  if (digits == 0) return FieldStatus::kBad;  // a lone point
  if (digits > kExactDigits) {
    const std::string_view s = trim(f);
    return convertSigned(s, (s[0] == '+' || s[0] == '-') ? 1 : 0, out);
  }
  const double v = static_cast<double>(mant) / kPow10[d];
  out = neg ? -v : v;
  return FieldStatus::kValue;
}

std::optional<double> parseDouble(std::string_view line, std::size_t col, std::size_t width) {
  double v = 0.0;
  if (parseDouble(line, col, width, v) != FieldStatus::kValue) return std::nullopt;
  return v;
}

std::optional<int> parseInt(std::string_view line, std::size_t col, std::size_t width) {
  int v = 0;
  if (parseInt(line, col, width, v) != FieldStatus::kValue) return std::nullopt;
  return v;
}

std::string_view headerLabel(std::string_view line) { return trim(field(line, 60, 20)); }

std::string printable(std::string_view s, std::size_t max_len) {
  std::string out;
  const std::size_t n = s.size() < max_len ? s.size() : max_len;
  out.reserve(n + 3);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    out += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  }
  if (s.size() > n) out += "...";
  return out;
}

LineReader::LineReader(std::istream& in, std::size_t max_len) : buf_(in.rdbuf()), max_len_(max_len) {
  line_.reserve(max_len < 256 ? max_len : 256);
}

int LineReader::get() {
  if (chunk_pos_ == chunk_len_) {
    if (eof_ || buf_ == nullptr) return -1;
    const auto n = buf_->sgetn(chunk_, sizeof chunk_);
    if (n <= 0) {
      eof_ = true;
      return -1;
    }
    chunk_len_ = static_cast<std::size_t>(n);
    chunk_pos_ = 0;
  }
  return static_cast<unsigned char>(chunk_[chunk_pos_++]);
}

bool LineReader::next(std::string_view& line) {
  if (pushed_back_) {
    pushed_back_ = false;
    ++line_no_;
    line = line_;
    return true;
  }
  line_.clear();
  clipped_ = false;
  int c = get();
  if (c < 0) return false;
  // Copy runs of ordinary bytes straight from the chunk; only the ending needs a byte look.
  for (;;) {
    if (c == '\n') break;
    if (c == '\r') {
      const int n = get();
      if (n >= 0 && n != '\n') --chunk_pos_;  // lone CR ends the line; keep the next byte
      break;
    }
    if (line_.size() < max_len_)
      line_ += static_cast<char>(c);
    else
      clipped_ = true;
    std::size_t end = chunk_pos_;
    while (end < chunk_len_ && chunk_[end] != '\n' && chunk_[end] != '\r') ++end;
    const std::size_t room = max_len_ - line_.size();
    const std::size_t run = end - chunk_pos_;
    line_.append(chunk_ + chunk_pos_, run < room ? run : room);
    if (run > room) clipped_ = true;
    chunk_pos_ = end;
    c = get();
    if (c < 0) break;
  }
  ++line_no_;
  line = line_;
  return true;
}

void LineReader::unget() {
  pushed_back_ = true;
  --line_no_;
}

bool LineReader::hasControlBytes() const {
  for (char ch : line_) {
    const auto c = static_cast<unsigned char>(ch);
    if ((c < 0x20 && c != '\t') || c == 0x7f) return true;
  }
  return false;
}

}  // namespace canyon::gnss

#include "solution/text_parse.h"

#include <charconv>
#include <cmath>
#include <istream>

#include <fmt/format.h>

namespace canyon::detail {

std::vector<TextLine> readLines(std::istream& in) {
  std::vector<TextLine> lines;
  std::string s;
  std::size_t n = 0;
  while (std::getline(in, s)) {
    if (!s.empty() && s.back() == '\r') s.pop_back();
    lines.push_back({++n, std::move(s)});
    s.clear();
  }
  return lines;
}

std::string_view trim(std::string_view s) {
  const auto ws = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; };
  while (!s.empty() && ws(s.front())) s.remove_prefix(1);
  while (!s.empty() && ws(s.back())) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> splitFields(std::string_view s, char sep) {
  std::vector<std::string_view> out;
  for (;;) {
    const std::size_t p = s.find(sep);
    out.push_back(trim(s.substr(0, p)));
    if (p == std::string_view::npos) break;
    s.remove_prefix(p + 1);
  }
  return out;
}

std::vector<std::string_view> splitTokens(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  const auto sep = [](char c) { return c == ' ' || c == '\t' || c == ','; };
  while (i < s.size()) {
    while (i < s.size() && sep(s[i])) ++i;
    const std::size_t b = i;
    while (i < s.size() && !sep(s[i])) ++i;
    if (i > b) out.push_back(s.substr(b, i - b));
  }
  return out;
}

std::optional<double> parseDouble(std::string_view s) {
  s = trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return std::nullopt;
  double v = 0.0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<int64_t> parseInt(std::string_view s) {
  s = trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return std::nullopt;
  int64_t v = 0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size()) return std::nullopt;
  return v;
}

bool looksBinary(std::string_view s) {
  for (const unsigned char c : s)
    if ((c < 0x20 && c != '\t' && c != '\r' && c != '\n') || c == 0x7f) return true;
  return false;
}

void RowTally::bad(std::size_t line, const std::string& reason) {
  if (bad_++ == 0) {
    first_bad_ = line;
    first_reason_ = reason;
  }
  diag_.warn(file_, line, diag_.strict() ? reason : reason + "; row skipped");
}

void RowTally::finish(std::size_t last_line) const {
  if (good_ == 0) {
    if (bad_ == 0) throw InputError(file_, last_line, "no trajectory rows");
    throw InputError(file_, first_bad_, fmt::format("no intact trajectory row ({} damaged; first: {})", bad_, first_reason_));
  }
  // More than a fifth damaged: the file is more likely the wrong kind than a damaged good one.
  if (bad_ * 5 > good_ + bad_)
    throw InputError(file_, first_bad_,
                     fmt::format("{} of {} rows damaged (more than 20 %); first: {}", bad_, good_ + bad_, first_reason_));
}

}  // namespace canyon::detail

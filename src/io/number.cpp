#include "imualign/io/number.hpp"

#include <fast_float/fast_float.h>

#include <cctype>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <system_error>

#include "imualign/io/gyro_log.hpp"  // printable

namespace imualign::io {
namespace {

bool is_digit(char c) { return c >= '0' && c <= '9'; }

// Why `text` (already known not to be a valid number) is refused.
NumberStatus classify(std::string_view text) {
  if (text.empty()) return NumberStatus::kEmpty;
  const char f = text.front(), b = text.back();
  if (f == '"' || f == '\'') return NumberStatus::kQuoted;
  if (f == ' ' || f == '\t' || b == ' ' || b == '\t') return NumberStatus::kSpace;
  if (f == '+') return NumberStatus::kLeadingPlus;
  std::string_view body = text;
  if (body.front() == '-') body.remove_prefix(1);
  std::string lower;
  for (char c : body) lower.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  if (lower == "nan" || lower == "inf" || lower == "infinity" || lower.rfind("nan(", 0) == 0) return NumberStatus::kNonFiniteText;
  if (lower.size() > 2 && lower[0] == '0' && lower[1] == 'x') return NumberStatus::kHex;
  const auto comma = text.find(',');
  if (comma != std::string_view::npos && comma > 0 && comma + 1 < text.size() && is_digit(text[comma - 1]) &&
      is_digit(text[comma + 1])) {
    return NumberStatus::kDecimalComma;
  }
  return NumberStatus::kSyntax;
}

}  // namespace

NumberStatus read_number(std::string_view text, double& out) noexcept {
  const char* first = text.data();
  const char* last = first + text.size();
  // fast_float takes "nan", "inf" and (in some versions) a leading '+': accept only a sign
  // '-' followed by a digit or '.'.
  const char* p = first;
  if (p < last && *p == '-') ++p;
  if (p == last || !(is_digit(*p) || (*p == '.' && p + 1 < last && is_digit(p[1])))) return classify(text);
  double v = 0.0;
  const auto res = fast_float::from_chars(first, last, v);
  if (res.ptr != last || (res.ec != std::errc() && res.ec != std::errc::result_out_of_range)) {
    if (res.ptr == last) return NumberStatus::kSyntax;
    return classify(text);
  }
  if (!std::isfinite(v)) return NumberStatus::kOverflow;
  out = v;  // an underflow (1e-400) is 0 or a subnormal: accepted
  return NumberStatus::kOk;
}

NumberStatus read_integer(std::string_view text, long long lo, long long hi, long long& out) noexcept {
  const char* first = text.data();
  const char* last = first + text.size();
  const char* p = first;
  if (p < last && *p == '-') ++p;
  if (p == last || !is_digit(*p)) return classify(text);
  long long v = 0;
  const auto res = std::from_chars(first, last, v);
  if (res.ec == std::errc::result_out_of_range) return NumberStatus::kOutOfRange;
  if (res.ec != std::errc() || res.ptr != last) {
    double d = 0.0;
    return read_number(text, d) == NumberStatus::kOk ? NumberStatus::kNotInteger : classify(text);
  }
  if (v < lo || v > hi) return NumberStatus::kOutOfRange;
  out = v;
  return NumberStatus::kOk;
}

std::string describe_number_problem(NumberStatus status, std::string_view text, long long lo, long long hi) {
  const std::string shown = printable(text.substr(0, 40));
  const std::string found = "found '" + shown + "'";
  switch (status) {
    case NumberStatus::kOk:
      return "a valid number";
    case NumberStatus::kEmpty:
      return "empty field, expected a number";
    case NumberStatus::kQuoted:
      return "expected a number, found " + shown + " (quoted fields are not supported: write plain numbers)";
    case NumberStatus::kSpace:
      return "expected a number, " + found + " (no spaces around numbers)";
    case NumberStatus::kLeadingPlus:
      return "expected a number, " + found + " (no leading '+': write " + printable(text.substr(1, 40)) + ")";
    case NumberStatus::kHex:
      return "expected a number, " + found + " (hexadecimal numbers are not accepted: write decimal)";
    case NumberStatus::kNonFiniteText:
      return "expected a finite number, " + found;
    case NumberStatus::kDecimalComma:
      return "expected a number, " + found + " (a decimal comma? write a decimal point)";
    case NumberStatus::kOverflow:
      return "expected a finite number, " + found + " (beyond the range of a double, about 1.8e308)";
    case NumberStatus::kNotInteger:
      return "expected an integer, " + found;
    case NumberStatus::kOutOfRange:
      return "expected an integer from " + std::to_string(lo) + " to " + std::to_string(hi) + ", " + found;
    case NumberStatus::kSyntax:
      break;
  }
  return "expected a number, " + found;
}

double number_or_throw(std::string_view text, const std::string& what) {
  double v = 0.0;
  const NumberStatus s = read_number(text, v);
  if (s != NumberStatus::kOk) throw std::invalid_argument(what + ": " + describe_number_problem(s, text));
  return v;
}

long long integer_or_throw(std::string_view text, long long lo, long long hi, const std::string& what) {
  long long v = 0;
  const NumberStatus s = read_integer(text, lo, hi, v);
  if (s != NumberStatus::kOk) throw std::invalid_argument(what + ": " + describe_number_problem(s, text, lo, hi));
  return v;
}

}  // namespace imualign::io

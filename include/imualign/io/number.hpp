#pragma once
// The one number reader of the project (issue 12, item 4): every number read from text -
// CSV fields, header metadata, segment tables, CLI flags and vector flags - goes through
// it, so the syntax is the same everywhere:
//
//   [-] digits [. digits] [(e|E) [+|-] digits]     (also "-.5" and "5.")
//
// Refused: an empty field, a leading '+', spaces, quotes, hexadecimal (0x1p3), the words
// nan / inf / infinity, a decimal comma, trailing characters, and a value that overflows
// to infinity (1e400). A value below the smallest double rounds to 0 and is accepted.
// Integers: an optional '-' and digits only (no point, no exponent), within the caller's
// range.
#include <string>
#include <string_view>

namespace imualign::io {

enum class NumberStatus {
  kOk,
  kEmpty,          // ""
  kSyntax,         // not a number, or trailing characters ("0.0l")
  kLeadingPlus,    // "+1"
  kSpace,          // " 1", "1 "
  kQuoted,         // "\"1\""
  kHex,            // "0x10"
  kNonFiniteText,  // "nan", "-inf", "infinity"
  kDecimalComma,   // "1,5"
  kOverflow,       // "1e400"
  kNotInteger,     // "1.5" or "1e3" where an integer is expected
  kOutOfRange,     // an integer beyond the caller's range
};

// Strict decimal number; `out` is set only on kOk.
NumberStatus read_number(std::string_view text, double& out) noexcept;

// Strict integer in [lo, hi]; `out` is set only on kOk.
NumberStatus read_integer(std::string_view text, long long lo, long long hi, long long& out) noexcept;

// What is wrong, for a message: e.g. "expected a number, found '+1' (no leading '+': write 1)".
// `text` is shown with non-printable bytes escaped and cut to 40 characters; lo and hi
// are quoted for kOutOfRange.
std::string describe_number_problem(NumberStatus status, std::string_view text, long long lo = 0, long long hi = 0);

// Convenience for option parsing: the number, or std::invalid_argument("<what>: <problem>").
double number_or_throw(std::string_view text, const std::string& what);
long long integer_or_throw(std::string_view text, long long lo, long long hi, const std::string& what);

}  // namespace imualign::io

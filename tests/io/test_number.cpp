// The shared strict number reader (io/number.hpp): what it accepts is exactly what
// strtod would read for plain decimal text, and every other form is refused with the
// reason. References: the values are compared with the exact doubles of the literals.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cfloat>
#include <climits>
#include <cstdlib>
#include <string>

#include "imualign/io/number.hpp"

using namespace imualign::io;
using ::testing::HasSubstr;

namespace {
NumberStatus status_of(const std::string& text) {
  double v = 0.0;
  return read_number(text, v);
}
}  // namespace

TEST(NumberReader, AcceptsPlainDecimalsAndGivesTheNearestDouble) {
  const char* good[] = {"0", "-0", "1", "-1", "0.5", "-.5", ".25", "5.", "1e3", "1E-3", "1e+3", "-2.5e-7",
                        "123456789012345678901234567890", "1.7976931348623157e308", "4.9e-324", "1e-400"};
  for (const char* text : good) {
    double v = -99.0;
    ASSERT_EQ(read_number(text, v), NumberStatus::kOk) << text;
    EXPECT_EQ(v, std::strtod(text, nullptr)) << text;  // strtod rounds to nearest: the reference
  }
}

TEST(NumberReader, RefusesEveryOtherFormWithItsReason) {
  EXPECT_EQ(status_of(""), NumberStatus::kEmpty);
  EXPECT_EQ(status_of("+1"), NumberStatus::kLeadingPlus);
  EXPECT_EQ(status_of(" 1"), NumberStatus::kSpace);
  EXPECT_EQ(status_of("1 "), NumberStatus::kSpace);
  EXPECT_EQ(status_of("\"1\""), NumberStatus::kQuoted);
  EXPECT_EQ(status_of("0x10"), NumberStatus::kHex);
  EXPECT_EQ(status_of("-0x1p3"), NumberStatus::kHex);
  EXPECT_EQ(status_of("nan"), NumberStatus::kNonFiniteText);
  EXPECT_EQ(status_of("NaN"), NumberStatus::kNonFiniteText);
  EXPECT_EQ(status_of("-inf"), NumberStatus::kNonFiniteText);
  EXPECT_EQ(status_of("Infinity"), NumberStatus::kNonFiniteText);
  EXPECT_EQ(status_of("1,5"), NumberStatus::kDecimalComma);
  EXPECT_EQ(status_of("1e400"), NumberStatus::kOverflow);
  EXPECT_EQ(status_of("-1.8e308"), NumberStatus::kOverflow);
  for (const char* bad : {"1e", "1.2.3", "0.0l", "--1", "-", ".", "e3", "1e3x", "1_000", "١"}) {
    EXPECT_EQ(status_of(bad), NumberStatus::kSyntax) << bad;
  }
  double v = 42.0;
  (void)read_number("abc", v);
  EXPECT_EQ(v, 42.0);  // untouched on failure
}

TEST(NumberReader, IntegersAreDigitsOnlyWithinTheRange) {
  long long v = 0;
  EXPECT_EQ(read_integer("0", 0, 10, v), NumberStatus::kOk);
  EXPECT_EQ(read_integer("-7", -10, 10, v), NumberStatus::kOk);
  EXPECT_EQ(v, -7);
  EXPECT_EQ(read_integer("9223372036854775807", LLONG_MIN, LLONG_MAX, v), NumberStatus::kOk);
  EXPECT_EQ(v, LLONG_MAX);
  EXPECT_EQ(read_integer("9223372036854775808", LLONG_MIN, LLONG_MAX, v), NumberStatus::kOutOfRange);
  EXPECT_EQ(read_integer("11", 0, 10, v), NumberStatus::kOutOfRange);
  EXPECT_EQ(read_integer("-1", 0, 10, v), NumberStatus::kOutOfRange);
  EXPECT_EQ(read_integer("1.5", 0, 10, v), NumberStatus::kNotInteger);
  EXPECT_EQ(read_integer("1e3", 0, 10000, v), NumberStatus::kNotInteger);
  EXPECT_EQ(read_integer("+3", 0, 10, v), NumberStatus::kLeadingPlus);
  EXPECT_EQ(read_integer("0x3", 0, 10, v), NumberStatus::kHex);
  EXPECT_EQ(read_integer("", 0, 10, v), NumberStatus::kEmpty);
  EXPECT_EQ(read_integer("3a", 0, 10, v), NumberStatus::kSyntax);
}

TEST(NumberReader, MessagesNameTheTextAndTheReason) {
  EXPECT_EQ(describe_number_problem(NumberStatus::kLeadingPlus, "+1.5"),
            "expected a number, found '+1.5' (no leading '+': write 1.5)");
  EXPECT_EQ(describe_number_problem(NumberStatus::kNonFiniteText, "nan"), "expected a finite number, found 'nan'");
  EXPECT_THAT(describe_number_problem(NumberStatus::kOverflow, "1e400"), HasSubstr("found '1e400' (beyond the range"));
  EXPECT_EQ(describe_number_problem(NumberStatus::kOutOfRange, "11", 0, 10), "expected an integer from 0 to 10, found '11'");
  EXPECT_THAT(describe_number_problem(NumberStatus::kSyntax, std::string("a\x01", 2)), HasSubstr("'a\\x01'"));
  EXPECT_THROW(number_or_throw("0x1", "--rate"), std::invalid_argument);
  try {
    number_or_throw("1,5", "--rate-dps");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("--rate-dps: expected a number, found '1,5' (a decimal comma?"));
  }
  EXPECT_EQ(integer_or_throw("12", 0, 100, "--n"), 12);
}

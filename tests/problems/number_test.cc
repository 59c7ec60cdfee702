// rcmik/problems/number.h: the one number parser of scenarios, CSV paths and the CLI.
#include "rcmik/problems/number.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <utility>

namespace rcmik {
namespace {

TEST(ParseNumberTest, DecimalNumbers) {
  const struct {
    const char* text;
    double value;
  } cases[] = {{"0", 0.0},         {"1", 1.0},      {"+1", 1.0},        {"-0.5", -0.5},
               {".5", 0.5},        {"5.", 5.0},     {"2.5e-3", 2.5e-3}, {"-1E+2", -100.0},
               {"1e-310", 1e-310}, {"0.406", 0.406}};
  for (const auto& c : cases) {
    double value = 123.0;
    ASSERT_TRUE(ParseNumber(c.text, value)) << c.text;
    EXPECT_EQ(value, c.value) << c.text;
  }
  double negative_zero = 1.0;
  ASSERT_TRUE(ParseNumber("-0", negative_zero));
  EXPECT_TRUE(std::signbit(negative_zero));
}

TEST(ParseNumberTest, NonFiniteSpellingsParseAsNonFinite) {
  const double inf = std::numeric_limits<double>::infinity();
  const struct {
    const char* text;
    double value;
  } infinite[] = {{"inf", inf},   {"-inf", -inf},  {"+INF", inf},  {"Infinity", inf}, {".inf", inf},
                  {"+.inf", inf}, {"-.Inf", -inf}, {"1e999", inf}, {"-1e999", -inf}};
  for (const auto& c : infinite) {
    double value = 0.0;
    ASSERT_TRUE(ParseNumber(c.text, value)) << c.text;
    EXPECT_EQ(value, c.value) << c.text;
  }
  for (const char* text : {"nan", "NaN", ".nan", ".NAN", "-nan"}) {
    double value = 0.0;
    ASSERT_TRUE(ParseNumber(text, value)) << text;
    EXPECT_TRUE(std::isnan(value)) << text;
  }
}

TEST(ParseNumberTest, RejectsWhatIsNotANumber) {
  for (const char* text :
       {"",    "+",   "-",   "abc",  "1,5", "1.2.3", " 1", "1 ",  "1e",        "e5",
        "+-1", "--1", "++1", "0x10", "1f",  ".",     "-.", ".in", ".infinity", "true"}) {
    double value = 0.0;
    EXPECT_FALSE(ParseNumber(text, value)) << "'" << text << "'";
  }
}

TEST(ParseIntegerTest, DecimalIntegersWithOneOptionalSign) {
  const std::pair<const char*, long long> cases[] = {
      {"0", 0},   {"7", 7},    {"+5", 5},
      {"-3", -3}, {"-03", -3}, {"010", 10},
      {"00", 0},  {"-0", 0},   {"9223372036854775807", 9223372036854775807LL}};
  for (const auto& [text, expected] : cases) {
    long long value = -1;
    EXPECT_EQ(ParseInteger(text, value), IntegerText::kInteger) << text;
    EXPECT_EQ(value, expected) << text;
  }
}

TEST(ParseIntegerTest, RejectsWhatIsNotADecimalInteger) {
  // "+-5" had been read as -5 by the scenario and suite readers (each
  // stripped the '+' before from_chars).
  for (const char* text : {"", "+", "-", "+-5", "-+5", "++5", "--5", "0x10", "1e1", "1.0", " 5",
                           "5 ", "1_000", "five", "inf"}) {
    long long value = 0;
    EXPECT_EQ(ParseInteger(text, value), IntegerText::kNotAnInteger) << "'" << text << "'";
  }
}

TEST(ParseIntegerTest, PastSixtyFourBitsIsOutOfRange) {
  for (const char* text :
       {"9223372036854775808", "-9223372036854775809", "+99999999999999999999999"}) {
    long long value = 0;
    EXPECT_EQ(ParseInteger(text, value), IntegerText::kOutOfRange) << text;
  }
}

}  // namespace
}  // namespace rcmik

// rcmik/problems/number.h: the one number parser of scenarios, CSV paths and the CLI.
#include "rcmik/problems/number.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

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

}  // namespace
}  // namespace rcmik

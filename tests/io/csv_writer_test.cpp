#include "io/csv_writer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>

namespace tsp {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string fixed(double value, int decimals) {
  CsvWriter w;
  w.fixed(value, decimals);
  return w.str();
}

std::string exact(double value) {
  CsvWriter w;
  w.exact(value);
  return w.str();
}

// The reference: printf rounds the exact binary value, half to even on ties.
std::string printf_fixed(double value, int decimals) {
  char buf[512];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  return buf;
}

TEST(CsvWriter, FixedMatchesPrintfOnRandomValues) {
  std::mt19937_64 rng(20240601);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int checked = 0;
  for (int i = 0; i < 300000; ++i) {
    const int decimals = static_cast<int>(rng() % 10);
    // Magnitudes from 1e-5 up to where the integer path ends (9e15 / 10^decimals).
    const double max_exp = 15.9 - decimals;
    const double exponent = -5.0 + (max_exp + 5.0) * (0.5 + 0.5 * unit(rng));
    double value = unit(rng) * std::pow(10.0, exponent);
    // A third of the values sit on or next to a rounding tie of the last digit.
    if (i % 3 == 0) {
      const double step = std::pow(10.0, -decimals - 1);
      value = (std::round(value / step) + (i % 2 ? 0.0 : 0.5)) * step;
    }
    if (!(std::fabs(value) * std::pow(10.0, decimals) < 9.0e15)) continue;
    ASSERT_EQ(fixed(value, decimals), printf_fixed(value, decimals))
        << "value " << std::hexfloat << value << " decimals " << decimals;
    ++checked;
  }
  EXPECT_GT(checked, 250000);
}

TEST(CsvWriter, FixedRoundsLikePrintf) {
  EXPECT_EQ(fixed(1.5, 1), "1.5");
  EXPECT_EQ(fixed(-1.5, 1), "-1.5");
  EXPECT_EQ(fixed(-12.3456, 2), "-12.35");
  EXPECT_EQ(fixed(2.0, 3), "2.000");
  EXPECT_EQ(fixed(0.0, 2), "0.00");
  EXPECT_EQ(fixed(123456.789, 0), "123457");
  EXPECT_EQ(fixed(0.999, 2), "1.00");
  EXPECT_EQ(fixed(-0.999, 2), "-1.00");
  // Exact binary ties go to the even digit, as printf does.
  EXPECT_EQ(fixed(0.125, 2), "0.12");
  EXPECT_EQ(fixed(0.375, 2), "0.38");
  EXPECT_EQ(fixed(2.5, 0), "2");
  EXPECT_EQ(fixed(3.5, 0), "4");
  EXPECT_EQ(fixed(-2.5, 0), "-2");
  // Decimal "ties" are not ties in binary: 1.005 is stored below 1.005, and
  // 0.277201645 below its tie, though value * 10^d rounds up to the tie.
  EXPECT_EQ(fixed(1.005, 2), "1.00");
  EXPECT_EQ(fixed(0.277201645, 8), "0.27720164");
  EXPECT_EQ(fixed(-18.01337185, 7), printf_fixed(-18.01337185, 7));
  // A negative value that rounds to zero keeps its sign, as in printf.
  EXPECT_EQ(fixed(-0.001, 2), "-0.00");
  EXPECT_EQ(fixed(-0.0, 1), "-0.0");
}

TEST(CsvWriter, FixedClampsDecimals) {
  EXPECT_EQ(fixed(1.25, -3), "1");
  EXPECT_EQ(fixed(1.0 / 3.0, 12), "0.333333333");
}

TEST(CsvWriter, FixedFallsBackToExactFormWhenTooLarge) {
  for (double v : {1e20, -3.5e17, 1.2345e300}) {
    const std::string s = fixed(v, 3);
    EXPECT_EQ(s, exact(v));
    EXPECT_EQ(std::strtod(s.c_str(), nullptr), v) << s;
  }
  // Just below the limit the fixed form is still used, and still exact.
  EXPECT_EQ(fixed(8.9e15, 0), printf_fixed(8.9e15, 0));
  EXPECT_EQ(fixed(8999999.123456789, 9), printf_fixed(8999999.123456789, 9));
}

TEST(CsvWriter, NaNIsAnEmptyField) {
  CsvWriter w;
  w.fixed(1.0, 0);
  w.fixed(kNaN, 3);
  w.exact(kNaN);
  w.fixed(4.0, 1);
  w.end_row();
  w.fixed(kNaN, 2);
  w.end_row();
  EXPECT_EQ(w.str(), "1,,,4.0\n\n");
}

TEST(CsvWriter, ExactRoundTripsThroughStrtod) {
  std::mt19937_64 rng(99);
  int checked = 0;
  for (int i = 0; i < 200000; ++i) {
    // Random bit patterns cover every exponent, subnormals included.
    const std::uint64_t bits = rng();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    if (!std::isfinite(v)) continue;
    const std::string s = exact(v);
    const double back = std::strtod(s.c_str(), nullptr);
    ASSERT_EQ(std::memcmp(&back, &v, sizeof v), 0) << s;
    ++checked;
  }
  EXPECT_GT(checked, 190000);
  for (double v : {0.1, -0.0, 5e-324, 1.7976931348623157e308, 2.2250738585072014e-308}) {
    const std::string s = exact(v);
    const double back = std::strtod(s.c_str(), nullptr);
    EXPECT_EQ(std::memcmp(&back, &v, sizeof v), 0) << s;
  }
  EXPECT_EQ(exact(0.1), "0.1");  // shortest form, not 0.1000000000000000055...
  EXPECT_EQ(exact(-2.5), "-2.5");
}

TEST(CsvWriter, BuildsRowsCommentsAndHeaders) {
  CsvWriter w(64);
  w.comment("tsp-filter 0.1");
  w.header("t,name,count");
  w.fixed(0.5, 2);
  w.text("alpha");
  w.integer(-42);
  w.end_row();
  w.integer(std::numeric_limits<std::int64_t>::min());
  w.text("");
  w.integer(std::numeric_limits<std::int64_t>::max());
  w.end_row();
  EXPECT_EQ(w.str(),
            "# tsp-filter 0.1\nt,name,count\n0.50,alpha,-42\n"
            "-9223372036854775808,,9223372036854775807\n");
  EXPECT_EQ(w.size(), w.str().size());
  w.clear();
  EXPECT_EQ(w.size(), 0u);
  w.integer(1);  // no leading comma after clear()
  w.end_row();
  EXPECT_EQ(w.str(), "1\n");
}

// A value remembered is written as exact() writes it, -0.0 apart from 0.0,
// and past the values it remembers it still writes them right.
TEST(CsvWriter, RecurringWritesWhatExactWrites) {
  CsvWriter w;
  std::string expected;
  const double values[] = {0.5, 1, 2, 3, 0.1, -0.0, 0.0, 1e-7, 123456789.125, 7, 8, 9, 10, 11};
  for (int pass = 0; pass < 3; ++pass)
    for (double v : values) {
      w.recurring(v);
      w.fixed(1.0, 1);
      w.end_row();
      expected += exact(v) + ",1.0\n";
    }
  w.recurring(kNaN);
  w.end_row();
  expected += "\n";
  EXPECT_EQ(w.str(), expected);
  EXPECT_EQ(exact(-0.0), "-0");
}

// Text past what str() handed out: the writer's room comes back, and a long
// text (past the room and past the first allocation) is kept whole.
TEST(CsvWriter, WritesOnAfterStrAndPastItsFirstRoom) {
  CsvWriter w;
  w.fixed(1.25, 2);
  EXPECT_EQ(w.str(), "1.25");
  w.fixed(-3.5, 1);
  w.exact(0.1);
  const std::string long_text(10000, 'x');
  w.text(long_text);
  w.integer(5);
  w.end_row();
  EXPECT_EQ(w.str(), "1.25,-3.5,0.1," + long_text + ",5\n");
  EXPECT_EQ(w.view(), w.str());
  std::string many;
  CsvWriter v(16);
  for (int i = 0; i < 100000; ++i) {
    v.fixed(i * 0.001, 3);
    v.end_row();
    many += printf_fixed(i * 0.001, 3) + "\n";
  }
  EXPECT_EQ(v.view(), many);
}

}  // namespace
}  // namespace tsp

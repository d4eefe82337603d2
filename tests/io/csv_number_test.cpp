// append_g against the precision formatter it stands in for (std::to_chars with a precision, printf's %.Ng): the
// same characters for every number tried, among them those its rounding argument singles out (halfway points, exact
// ties, powers of ten and carries, the edges of the exponents it handles).
#include "wheelset/io/csv_number.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace wheelset::io {
namespace {

std::string reference(double v, int digits) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, digits);
  return {buf, r.ptr};
}

std::string fast(double v, int digits) {
  std::string s = "x";  // appends, keeping what is there
  append_g(s, v, digits);
  return s.substr(1);
}

int check(const std::vector<double>& values) {
  int failures = 0;
  for (double v : values)
    for (int digits = 1; digits <= 15; ++digits) {
      const std::string want = reference(v, digits), got = fast(v, digits);
      if (want != got && ++failures <= 20)
        ADD_FAILURE() << "v = " << std::hexfloat << v << " digits " << digits << ": " << got << " instead of " << want;
    }
  return failures;
}

TEST(CsvNumber, MatchesPrintfOnSpecialValues) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(check({0.0, -0.0, 1.0, -1.0, 10.0, 100.0, 1e-4, 9.9999e-5, 1e-5, 0.1, 0.5, 0.125, 0.375, 2.5, 1e15, 1e16,
                   123456789012345.0, 9.5, 99.5, 0.95, 9.999999999999999, 999999.5, 1e100, 1.5e-300, 1e-290, 1e290, 3e-291, 1e-310, 5e-324,
                   -1e-320, std::numeric_limits<double>::max(), std::numeric_limits<double>::min(), inf, -inf,
                   std::nan(""), 71.42857142857143, 0.0499584, 45095.6831, -0.000866193}),
            0);
  // The sample's own rendering: the time series' column t at 2 ms.
  EXPECT_EQ(fast(0.002, 10), "0.002");
  EXPECT_EQ(fast(1e-5, 6), "1e-05");
  EXPECT_EQ(fast(-123456.0, 3), "-1.23e+05");
}

TEST(CsvNumber, MatchesPrintfOnExactTies) {
  // Values that are exactly halfway at some number of digits (m / 2^j, few digits): printf rounds them half to
  // even on the exact value, the one case append_g hands over.
  std::vector<double> v;
  for (int m = 1; m < 4000; ++m)
    for (int j = 0; j <= 12; ++j) v.push_back(std::ldexp(m, -j) * (m % 2 ? 1 : -1));
  EXPECT_EQ(check(v), 0);
}

TEST(CsvNumber, MatchesPrintfOnRandomNumbers) {
  std::mt19937_64 rng(20261218);
  std::vector<double> v;
  // Random bit patterns (every exponent), and numbers of a time series' sizes with few and many digits.
  for (int i = 0; i < 100000; ++i) {
    const double x = std::bit_cast<double>(rng());
    if (std::isfinite(x)) v.push_back(x);
  }
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> e(-12, 12);
  for (int i = 0; i < 100000; ++i) v.push_back(u(rng) * std::pow(10.0, e(rng)));
  for (int i = 0; i < 100000; ++i) v.push_back(std::round(u(rng) * 1e6) * std::pow(10.0, e(rng)));  // 6 digits
  // Neighbours of decimals that sit on a halfway point in decimal (x.xx5), one ulp either side.
  for (int i = 0; i < 30000; ++i) {
    const double h = (std::round(u(rng) * 1e5) + 0.5) * std::pow(10.0, e(rng));
    v.push_back(h);
    v.push_back(std::nextafter(h, 0.0));
    v.push_back(std::nextafter(h, 2 * h + 1));
  }
  // Neighbours of powers of ten and of the points where rounding carries into a new digit (10^k - 0.5 10^(k-N)).
  for (int k = -30; k <= 30; ++k)
    for (int digits = 1; digits <= 15; ++digits)
      for (double h : {std::pow(10.0, k), std::pow(10.0, k) - 0.5 * std::pow(10.0, k - digits)}) {
        double x = h;
        for (int i = 0; i < 4; ++i) x = std::nextafter(x, 0.0);
        for (int i = 0; i < 9; ++i, x = std::nextafter(x, 2 * x)) v.push_back(x);
      }
  EXPECT_EQ(check(v), 0);
}

}  // namespace
}  // namespace wheelset::io

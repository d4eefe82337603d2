#include "wheelset/io/csv_number.hpp"

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "wheelset/core/error.hpp"

namespace wheelset::io {
namespace {

char* write_precise(char* p, double v, int digits) {
  return std::to_chars(p, p + kNumberRoom, v, std::chars_format::general, digits).ptr;
}

constexpr double kPow10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                               1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};  // all exact

constexpr char kPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839404142434445464748495051525354"
    "555657585960616263646566676869707172737475767778798081828384858687888990919293949596979899";

}  // namespace

// %.Ng prints the exact binary value a = |v| rounded to N significant digits: the integer n nearest to
// t = a 10^s, s = N - 1 - X, with X the decimal exponent that puts n in [10^(N-1), 10^N) (after rounding). For
// |s| <= 22, 10^s is an exact double, so w = a * 10^s (or a / 10^-s) is t rounded once: |w - t| <= ulp(w)/2
// <= w 2^-53. Where w's fraction stands further than twice that from 1/2, t and w round to the same integer, which
// is then %.Ng's digits. The rest (t near a halfway point, exact ties among them, which printf breaks to even; |s|
// > 22; subnormal, huge or non-finite numbers) go to the precision formatter.
char* write_g(char* p, double v, int digits) {
  WHEELSET_ASSERT(digits >= 1 && digits <= 15);
  const double a = std::abs(v);
  if (a == 0 && std::isfinite(v)) {
    if (std::signbit(v)) *p++ = '-';
    *p = '0';
    return p + 1;
  }
  if (!(a >= 1e-290 && a <= 1e290)) return write_precise(p, v, digits);
  // X from the binary exponent (within one of the truth), then corrected against w's range.
  const int e2 = static_cast<int>((std::bit_cast<std::uint64_t>(a) >> 52) & 0x7ff) - 1023;
  int x = (e2 * 78913) >> 18;  // floor(e2 log10 2), 78913 / 2^18 = 0.30103 (exact for |e2| < 2^10)
  double w = 0;
  for (int pass = 0;; ++pass) {
    const int s = digits - 1 - x;
    if (pass == 3 || s > 22 || s < -22) return write_precise(p, v, digits);
    w = s >= 0 ? a * kPow10[s] : a / kPow10[-s];
    if (w >= kPow10[digits]) ++x;
    else if (w < kPow10[digits - 1]) --x;
    else break;
  }
  auto n = static_cast<std::uint64_t>(w);  // floor (w < 2^53)
  const double frac = w - static_cast<double>(n);  // exact
  if (std::abs(frac - 0.5) <= w * 2.3e-16) return write_precise(p, v, digits);
  if (frac > 0.5) ++n;
  if (n == static_cast<std::uint64_t>(kPow10[digits])) {  // 9.99... -> 10.0...
    n /= 10;
    ++x;
  }
  // The digits, two at a time in 32-bit arithmetic (a 64-bit division by 10 for each digit was the slow part),
  // written backwards from d + digits. d and the destination are padded so that every copy below moves a fixed 16
  // bytes (inlined moves instead of calls), of which only the first ones count.
  char d[32] = {};
  char* end = d + digits;
  auto two = [&](std::uint32_t u) {  // the last two digits of u
    end -= 2;
    std::memcpy(end, kPairs + 2 * (u % 100), 2);
    return u / 100;
  };
  std::uint32_t high = static_cast<std::uint32_t>(n);
  if (digits > 8) {
    std::uint32_t low = static_cast<std::uint32_t>(n % 100000000);
    for (int j = 0; j < 4; ++j) low = two(low);
    high = static_cast<std::uint32_t>(n / 100000000);
  }
  while (end - d >= 2) high = two(high);
  if (end > d) *--end = static_cast<char>('0' + high);
  int k = digits;
  while (k > 1 && d[k - 1] == '0') --k;  // %g drops trailing zeros
  if (v < 0) *p++ = '-';
  if (x >= -4 && x < digits) {  // fixed
    if (x < 0) {  // "0." and -x - 1 zeros, then the digits
      static constexpr char kZeros[8] = "0.00000";
      std::memcpy(p, kZeros, 8);
      p += 1 - x;
      std::memcpy(p, d, 16);
      p += k;
    } else if (k > x + 1) {  // x + 1 digits, the point, the rest
      std::memcpy(p, d, 16);
      p += x + 1;
      *p++ = '.';
      std::memcpy(p, d + x + 1, 16);
      p += k - x - 1;
    } else {  // an integer: the digits, then zeros up to x + 1 of them
      std::memcpy(p, d, 16);
      std::memset(p + k, '0', 16);
      p += x + 1;
    }
  } else {  // scientific, an exponent of at least two digits
    *p++ = d[0];
    if (k > 1) {
      *p++ = '.';
      std::memcpy(p, d + 1, 16);
      p += k - 1;
    }
    *p++ = 'e';
    *p++ = x < 0 ? '-' : '+';
    const int ax = x < 0 ? -x : x;
    if (ax >= 100) *p++ = static_cast<char>('0' + ax / 100);
    std::memcpy(p, kPairs + 2 * (ax % 100), 2);
    p += 2;
  }
  return p;
}

void append_g(std::string& out, double v, int digits) {
  char buf[kNumberRoom];
  out.append(buf, write_g(buf, v, digits));
}

}  // namespace wheelset::io

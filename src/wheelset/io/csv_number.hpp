#pragma once
// Numbers in the CSV outputs: `digits` significant digits, exactly as printf's %.<digits>g (and fmt's {:.<digits>g})
// writes them. A 10 s run's time series and criteria hold ~300,000 numbers; std::to_chars with a precision (libstdc++'s
// Ryu printf) took 28 % of such a run's instructions, so append_g scales the number by an exact power of ten, rounds
// it to an integer once and writes its digits, handing the cases where that rounding could differ from printf's
// (near-ties, exact ties, extreme exponents) to the precision formatter (csv_number.cpp says why this is exact).

#include <cstddef>
#include <string>

namespace wheelset::io {

/// The room write_g needs at p [bytes]: it may store beyond the characters it writes.
inline constexpr std::size_t kNumberRoom = 48;

/// Writes v as %.<digits>g would print it (1 <= digits <= 15) at p, which has kNumberRoom bytes; returns the end.
char* write_g(char* p, double v, int digits);
/// The same appended to a string.
void append_g(std::string& out, double v, int digits);

}  // namespace wheelset::io

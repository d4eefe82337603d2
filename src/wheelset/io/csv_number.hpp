#pragma once
// Numbers in the CSV outputs: `digits` significant digits, exactly as printf's %.<digits>g (and fmt's {:.<digits>g})
// writes them. A 10 s run's time series and criteria hold ~300,000 numbers; std::to_chars with a precision (libstdc++'s
// Ryu printf) took 28 % of such a run's instructions, so append_g takes the shortest round-trip digits instead
// (Ryu's shortest, several times quicker) and rounds them, which gives the same digits as %.Ng in every case but
// one, handed to the precision formatter (csv_number.cpp says why).

#include <string>

namespace wheelset::io {

/// Appends v as %.<digits>g would print it (1 <= digits <= 15).
void append_g(std::string& out, double v, int digits);

}  // namespace wheelset::io

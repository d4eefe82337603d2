#pragma once
// Numbers in the CSV outputs: `digits` significant digits, exactly as printf's %.<digits>g (and fmt's {:.<digits>g})
// writes them, by std::to_chars: 103 against 170 ns per number with fmt (bench/io_bench.cpp; a 10 s run's time
// series and criteria hold ~250,000 numbers).

#include <charconv>
#include <string>

namespace wheelset::io {

inline void append_g(std::string& out, double v, int digits) {
  char buf[32];
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, digits);
  out.append(buf, r.ptr);
}

}  // namespace wheelset::io

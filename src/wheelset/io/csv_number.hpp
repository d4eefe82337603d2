#pragma once
// Numbers in the CSV outputs: `digits` significant digits, exactly as printf's %.<digits>g (and fmt's {:.<digits>g})
// writes them, by std::to_chars, which formats a double several times faster than fmt's precision path (the time
// series of a run is ~200,000 numbers; bench/ measures both).

#include <charconv>
#include <string>

namespace wheelset::io {

inline void append_g(std::string& out, double v, int digits) {
  char buf[32];
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, digits);
  out.append(buf, r.ptr);
}

/// ",v" for each value.
template <class... T>
void append_fields(std::string& out, int digits, T... v) {
  ((out += ',', append_g(out, static_cast<double>(v), digits)), ...);
}

}  // namespace wheelset::io

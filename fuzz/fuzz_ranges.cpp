// The command line's value lists: FROM:TO:N or a,b,c (apps/wheelset/ranges.cpp).
#include <string>

#include "fuzz_input.hpp"
#include "ranges.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  wheelset::fuzz::expect_clean([&] { wheelset::cli::parse_values(text, "--speeds"); });
  return 0;
}

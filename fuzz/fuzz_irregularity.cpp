// The measured-irregularity reader.
#include "fuzz_input.hpp"
#include "wheelset/io/irregularity_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto file = wheelset::fuzz::as_file(data, size, ".csv");
  wheelset::fuzz::expect_clean([&] { wheelset::io::read_irregularity_file(file, 1.0); });
  return 0;
}

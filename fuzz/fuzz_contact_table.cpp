// The contact-table reader (the CSV of `wheelset geometry`, or a table computed elsewhere).
#include "fuzz_input.hpp"
#include "wheelset/io/contact_table_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto file = wheelset::fuzz::as_file(data, size, ".csv");
  wheelset::fuzz::expect_clean([&] { wheelset::io::read_contact_table(file); });
  return 0;
}

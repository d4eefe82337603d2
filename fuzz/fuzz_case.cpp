// The case reader with --set overrides: the input up to the first NUL byte is the case file, each further
// NUL-separated part one override ("key=value"). Only the description is read (no contact table is built).
#include <string>
#include <vector>

#include "fuzz_input.hpp"
#include "wheelset/io/case_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::size_t end = text.find('\0');
  std::vector<std::string> overrides;
  for (std::size_t at = end; at != std::string::npos && at < text.size();) {
    const std::size_t next = text.find('\0', at + 1);
    overrides.push_back(text.substr(at + 1, next == std::string::npos ? std::string::npos : next - at - 1));
    at = next;
  }
  const auto file = wheelset::fuzz::as_file(data, end == std::string::npos ? size : end, ".toml");
  wheelset::fuzz::expect_clean([&] { wheelset::io::read_case_description(file, overrides); });
  return 0;
}

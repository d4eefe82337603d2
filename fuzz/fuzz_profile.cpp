// The profile readers: the first byte picks the format (text, SIMPACK, MiniProf) and the kind (wheel, rail), the
// rest is the file.
#include "fuzz_input.hpp"
#include "wheelset/io/profile_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const char* formats[] = {"text", "simpack", "miniprof"};
  static const char* extensions[] = {".txt", ".prw", ".ban"};
  const int f = data[0] % 3;
  wheelset::io::ProfileReadOptions o;
  o.format = formats[f];
  o.kind = (data[0] / 3) % 2 == 0 ? wheelset::io::ProfileKind::wheel : wheelset::io::ProfileKind::rail;
  const auto file = wheelset::fuzz::as_file(data + 1, size - 1, extensions[f]);
  wheelset::fuzz::expect_clean([&] { wheelset::io::read_profile(file, o); });
  return 0;
}

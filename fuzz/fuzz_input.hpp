#pragma once
// What the fuzz targets share: the input written to one temporary file per process (the readers take paths, as
// users give them), and the rule that a reader may refuse its input only with InputError or IoError (the tool's
// exit codes 2 and 3). Any other exception would be the tool's "internal error" (exit 1): a finding, so it aborts.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

#include "wheelset/core/error.hpp"

namespace wheelset::fuzz {

/// A file holding `size` bytes of `data`, with the extension `ext` (the profile reader picks its format by it).
inline std::filesystem::path as_file(const uint8_t* data, size_t size, const std::string& ext) {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("wheelset_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  const auto p = dir / ("input" + ext);
  std::ofstream(p, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data),
                                                              static_cast<std::streamsize>(size));
  return p;
}

/// Runs `read`; InputError and IoError are the reader's clear refusals, anything else aborts with its message.
template <class F>
void expect_clean(F&& read) {
  try {
    read();
  } catch (const InputError&) {
  } catch (const IoError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: an exception other than InputError / IoError: %s\n", e.what());
    std::abort();
  }
}

}  // namespace wheelset::fuzz

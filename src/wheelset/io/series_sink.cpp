#include "wheelset/io/series_sink.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "wheelset/core/error.hpp"
#include "wheelset/io/csv_number.hpp"

namespace wheelset::io {

static_assert(std::endian::native == std::endian::little, "the .npy data are written as '<f8'");

void SeriesSink::stream_to(core::AtomicFile* csv, core::AtomicFile* npy) {
  csv_file_ = csv;
  npy_file_ = binary_ ? npy : nullptr;
}

void SeriesSink::grow(std::size_t n) {  // geometrically, by at most 1 MB at a time (a sink held in memory)
  csv_.resize(std::max(used_ + n, std::min(2 * csv_.size(), csv_.size() + (1u << 20))) + 4096);
}

void SeriesSink::put(std::string_view s) {
  std::memcpy(room(s.size()), s.data(), s.size());
  used_ += s.size();
}

void SeriesSink::header(const std::string& line) {
  put(line);
  columns_.clear();
  std::string name;
  for (char c : line) {
    if (c == ',' || c == '\n') {
      columns_.push_back(name);
      name.clear();
    } else {
      name += c;
    }
  }
  if (npy_file_) npy_file_->write(npy_header(0));  // rewritten by finish()
}

void SeriesSink::spill(bool all) {
  if (csv_file_ && (all || used_ > kHeld)) {
    csv_file_->write(csv());
    used_ = 0;
  }
  if (npy_file_ && (all || values_.size() * sizeof(double) > kHeld)) {
    npy_file_->write({reinterpret_cast<const char*>(values_.data()), values_.size() * sizeof(double)});
    values_written_ += values_.size();
    values_.clear();
  }
}

void SeriesSink::finish() {
  spill(true);
  if (npy_file_) npy_file_->write_at(0, npy_header(rows_));
}

void SeriesSink::reserve(double rows, std::size_t row_bytes) {
  if (csv_file_) return;  // streaming: at most the spill size is held
  csv_.reserve(used_ + static_cast<std::size_t>(std::min(rows * static_cast<double>(row_bytes), 64e6)));
  if (binary_)
    values_.reserve(static_cast<std::size_t>(std::min(rows * static_cast<double>(columns_.size()), 8e6)));
}

char* SeriesSink::separate(std::size_t n) {
  char* p = room(n + 1);
  if (row_started_) *p++ = ',';
  row_started_ = true;
  return p;
}

void SeriesSink::number(double v, int digits) {
  char* p = separate(kNumberRoom);
  used_ = static_cast<std::size_t>(write_g(p, v, digits) - csv_.data());
  if (binary_) values_.push_back(v);
}

void SeriesSink::integer(int v) {
  char* p = separate(16);
  used_ = static_cast<std::size_t>(std::to_chars(p, p + 16, v).ptr - csv_.data());
  if (binary_) values_.push_back(v);
}

void SeriesSink::empty() {
  used_ = static_cast<std::size_t>(separate(0) - csv_.data());
  if (binary_) values_.push_back(std::numeric_limits<double>::quiet_NaN());
}

void SeriesSink::end_row() {
  *room(1) = '\n';
  ++used_;
  row_started_ = false;
  ++rows_;
  WHEELSET_ASSERT(!binary_ || values_written_ + values_.size() == rows_ * columns_.size());
  spill(false);
}

std::string SeriesSink::npy() const {
  if (!binary_) return {};
  WHEELSET_ASSERT(!npy_file_);
  std::string out = npy_header(rows_);
  out.append(reinterpret_cast<const char*>(values_.data()), values_.size() * sizeof(double));
  return out;
}

std::string SeriesSink::npy_header(std::size_t rows) const {
  // NPY format 1.0 (2.0 past a 64 KiB header): magic, version, header length, a Python dict literal padded with
  // spaces to a multiple of 64 bytes with its newline, then the rows.
  std::string dict = "{'descr': [";
  for (const std::string& c : columns_) {
    std::string quoted;
    for (char ch : c) quoted += ch == '\'' || ch == '\\' ? std::string("\\") + ch : std::string(1, ch);
    dict += fmt::format("('{}', '<f8'), ", quoted);
  }
  dict += fmt::format("], 'fortran_order': False, 'shape': ({:<20},), }}", rows);
  const bool v2 = dict.size() + 12 > 65535;
  const std::size_t prefix = v2 ? 12 : 10;
  dict.append(63 - (prefix + dict.size()) % 64, ' ');
  dict += '\n';
  std::string out = "\x93NUMPY";
  out += v2 ? '\x02' : '\x01';
  out += '\0';
  const auto len = static_cast<std::uint32_t>(dict.size());
  out.append(reinterpret_cast<const char*>(&len), v2 ? 4 : 2);
  out += dict;
  return out;
}

}  // namespace wheelset::io

#pragma once
// The time series as a run writes it: CSV text (each number with its own significant digits, io/csv_number.hpp)
// and, when asked for, the same rows as raw doubles for a NumPy .npy file (docs/outputs.md): a one-dimensional
// structured array with one float64 field per CSV column, named as the column's header (np.load(...)["y [m]"]),
// each number exact (the CSV rounds to 6-10 digits), about three quarters of the CSV's size and read without
// parsing. An empty CSV field is NaN there.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "wheelset/core/atomic_file.hpp"

namespace wheelset::io {

class SeriesSink {
 public:
  /// `binary`: keep the rows as doubles as well (for npy()).
  explicit SeriesSink(bool binary = false) : binary_(binary) {}

  /// What a streaming sink holds at most after a row [bytes] (more is written to its files): small, so that
  /// the buffer is reused from the processor's cache instead of growing into fresh memory.
  static constexpr std::size_t kHeld = std::size_t{64} << 10;
  /// Streams the rows to `csv` (and to `npy` when binary) as they come, holding at most about kHeld, so that a
  /// long run's time series never sits whole in memory; the files are complete after finish(). Before header().
  /// Without it the rows stay in memory (csv(), npy()).
  void stream_to(core::AtomicFile* csv, core::AtomicFile* npy);
  /// Streaming: writes what is held and the .npy header with the final row count (the files can be committed).
  void finish();
  /// The CSV header line, comma-separated, with its newline: the columns.
  void header(const std::string& line);
  /// Room for about `rows` rows of `row_bytes` CSV characters (at most 64 MB ahead).
  void reserve(double rows, std::size_t row_bytes);
  /// The next field of the current row: a number with `digits` significant digits, an integer, or an empty field.
  void number(double v, int digits);
  void integer(int v);
  void empty();
  /// Ends the row.
  void end_row();

  std::string_view csv() const { return {csv_.data(), used_}; }
  std::string take_csv() {
    csv_.resize(used_);
    used_ = 0;
    return std::move(csv_);
  }
  /// The .npy file of the rows so far (empty unless binary).
  std::string npy() const;

 private:
  /// Room for a field of up to n characters, after its comma if the row has begun (written): where the field goes.
  char* separate(std::size_t n);
  /// Room for n more characters at the end of the text: csv_ is kept longer than the text, whose length is used_,
  /// so that the numbers are written in place (io::write_g) without a copy.
  char* room(std::size_t n) {
    if (csv_.size() - used_ < n) grow(n);
    return csv_.data() + used_;
  }
  void grow(std::size_t n);
  void put(std::string_view s);
  /// The .npy header for `rows` rows: the same length for every count (the count is padded), so that a streamed
  /// file's header is rewritten in place at the end.
  std::string npy_header(std::size_t rows) const;
  void spill(bool all);
  bool binary_;
  core::AtomicFile* csv_file_ = nullptr;
  core::AtomicFile* npy_file_ = nullptr;
  std::size_t values_written_ = 0;  // doubles already streamed
  bool row_started_ = false;
  std::string csv_;
  std::size_t used_ = 0;  // the characters of csv_ that are text
  std::vector<std::string> columns_;
  std::vector<double> values_;
  std::size_t rows_ = 0;
};

}  // namespace wheelset::io

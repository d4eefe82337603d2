#pragma once
// Reading case files (TOML, via toml++) into plain config structs, with errors that name the file, line, column,
// key, value and unit. Every section tracks which keys were read; finish() rejects the rest,
// so a misspelt key is an error, not silently ignored. This is the only place that parses text into parameters.

#include <toml++/toml.h>

#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace wheelset::io {

/// Parses a TOML file. Throws InputError "file:line:col: message" on a syntax error, IoError if unreadable.
toml::table parse_toml_file(const std::filesystem::path& path);

/// Applies a command-line override "dotted.key=value" (value in TOML syntax; a bare word is taken as a string),
/// creating intermediate tables. Throws InputError naming the override when it is malformed.
void apply_override(toml::table& root, std::string_view assignment);

/// A view of one table of a case file with typed, unit-checked accessors.
class Section {
 public:
  /// `path` is the dotted name of the table ("" for the root), `file` the file name for messages.
  Section(const toml::table& table, std::string path, std::string file);

  bool has(std::string_view key) const;

  /// A number (integers accepted). Missing key: the default (or an error when there is none).
  double number(std::string_view key, std::string_view unit, std::optional<double> fallback = std::nullopt);
  /// As number(), additionally requiring > 0, >= 0, or lo <= x <= hi.
  double positive(std::string_view key, std::string_view unit, std::optional<double> fallback = std::nullopt);
  double non_negative(std::string_view key, std::string_view unit, std::optional<double> fallback = std::nullopt);
  double in_range(std::string_view key, std::string_view unit, double lo, double hi,
                  std::optional<double> fallback = std::nullopt);
  long integer(std::string_view key, std::optional<long> fallback = std::nullopt);
  /// An integer in [lo, hi] (a count or a cap: the message names the range).
  long integer_in(std::string_view key, long lo, long hi, std::optional<long> fallback = std::nullopt);
  bool boolean(std::string_view key, std::optional<bool> fallback = std::nullopt);
  std::string string(std::string_view key, std::optional<std::string> fallback = std::nullopt);
  /// A string that must be one of `choices`.
  std::string choice(std::string_view key, const std::vector<std::string>& choices,
                     std::optional<std::string> fallback = std::nullopt);
  /// An array of numbers.
  std::vector<double> numbers(std::string_view key, std::string_view unit,
                              std::optional<std::vector<double>> fallback = std::nullopt);
  /// A path, resolved relative to the directory of the case file.
  std::filesystem::path file_path(std::string_view key, std::optional<std::string> fallback = std::nullopt);

  /// A sub-table, if present.
  std::optional<Section> table(std::string_view key);
  /// An array of tables ([[key]] entries); empty when absent.
  std::vector<Section> tables(std::string_view key);

  /// Throws InputError for every key present but never read (the first one, with its position).
  void finish() const;

  /// "file:line:col: key 'path.key'" for messages about a key (or about the table when key is empty).
  std::string where(std::string_view key = {}) const;
  [[noreturn]] void fail(std::string_view key, std::string_view message) const;
  const std::string& file() const { return file_; }

 private:
  const toml::node* get(std::string_view key);
  const toml::table* table_;
  std::string path_, file_;
  std::set<std::string, std::less<>> used_;
};

}  // namespace wheelset::io

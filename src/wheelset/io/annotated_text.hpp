#pragma once
// The annotated text of the tool's data files (profiles, contact tables): lines of data, '#' comments, and
// annotations '#@ key = value' that describe the file. One reader for both formats.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace wheelset::io {

/// s without leading and trailing blanks (space, tab, CR, LF).
std::string trim(const std::string& s);
/// s in lower case (ASCII).
std::string lower(std::string s);

/// The lines of a text file; IoError "cannot open <what> '<path>'" if it cannot be read.
std::vector<std::string> read_lines(const std::filesystem::path& path, const char* what);

struct AnnotatedText {
  struct Annotation {
    std::string value;  ///< trimmed
    int line = 0;       ///< 1-based
  };
  std::map<std::string, Annotation> annotations;  ///< by key, lower case
  struct Line {
    int number = 0;    ///< 1-based
    std::string text;  ///< without its comment, trimmed, not empty
  };
  std::vector<Line> data;
};

/// Splits `lines` into annotations and data lines ('#' starts a comment; blank lines are dropped). An annotation
/// without '=' is an InputError naming `where` and the line.
AnnotatedText parse_annotated(const std::vector<std::string>& lines, const std::string& where);

}  // namespace wheelset::io

#include "wheelset/io/annotated_text.hpp"

#include <fmt/format.h>

#include <cctype>
#include <filesystem>
#include <fstream>

#include "wheelset/core/error.hpp"

namespace wheelset::io {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::vector<std::string> read_lines(const std::filesystem::path& path, const char* what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))  // (an ifstream opens a directory and reads nothing)
    throw InputError(fmt::format("{} '{}' is a directory, not a file", what, path.string()));
  std::ifstream in(path);
  if (!in) throw IoError(fmt::format("cannot open {} '{}'", what, path.string()));
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

AnnotatedText parse_annotated(const std::vector<std::string>& lines, const std::string& where) {
  AnnotatedText t;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const int ln = static_cast<int>(i) + 1;
    std::string l = lines[i];
    if (l.rfind("#@", 0) == 0) {
      const std::string body = l.substr(2);
      const auto eq = body.find('=');
      if (eq == std::string::npos)
        throw InputError(fmt::format("{}:{}: annotation needs '#@ key = value', got '{}'", where, ln, trim(l)));
      t.annotations[lower(trim(body.substr(0, eq)))] = {trim(body.substr(eq + 1)), ln};
      continue;
    }
    if (const auto h = l.find('#'); h != std::string::npos) l.erase(h);
    l = trim(l);
    if (!l.empty()) t.data.push_back({ln, std::move(l)});
  }
  return t;
}

}  // namespace wheelset::io

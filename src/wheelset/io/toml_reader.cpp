#include "wheelset/io/toml_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>

#include "wheelset/core/error.hpp"

namespace wheelset::io {
namespace {

std::string position(const toml::source_region& src, const std::string& file) {
  const std::string name = src.path ? std::string(*src.path) : file;
  if (src.begin.line == 0) return name;
  return fmt::format("{}:{}:{}", name, src.begin.line, src.begin.column);
}

std::string describe(const toml::node& n) {
  std::ostringstream ss;
  if (n.is_string()) ss << '"' << n.value_or(std::string_view{}) << '"';
  else if (n.is_table()) ss << "a table";
  else if (n.is_array()) ss << "an array";
  else n.visit([&](const auto& v) { ss << v; });
  return ss.str();
}

// The text as toml++ 3.3 may safely read it: in ASCII. For most code points outside ASCII toml++ 3.3's whitespace
// test (asked on any character outside a string, on some error paths inside one too) reaches its
// __builtin_unreachable: undefined behaviour, found by fuzz_case under UBSan (upstream marzer/tomlplusplus#190).
// So every character outside ASCII in a string becomes its \u or \U escape (a literal string becomes the basic
// string of the same value: its backslashes and double quotes escaped), one in a comment becomes '?', and one
// anywhere else (where TOML allows none), a backslash before one, or a byte that is not UTF-8 is refused: `bad` is
// then set to its offset. Lines keep their numbers; a column after a rewritten string may differ from the file's.
// A leading UTF-8 byte-order mark is dropped, as toml++ does.
std::string ascii_toml(std::string_view text, std::size_t& bad) {
  enum class In { code, comment, basic, literal, multi_basic, multi_literal } in = In::code;
  std::string out;
  out.reserve(text.size() + text.size() / 8);
  bad = std::string_view::npos;
  auto high = [&](std::size_t i) { return i < text.size() && static_cast<unsigned char>(text[i]) >= 0x80; };
  // The UTF-8 sequence at i: its code point and length, or length 0 where it is none.
  auto decode = [&](std::size_t i, char32_t& cp) -> std::size_t {
    const auto b = static_cast<unsigned char>(text[i]);
    const std::size_t n = b >= 0xF5 ? 0 : b >= 0xF0 ? 4 : b >= 0xE0 ? 3 : b >= 0xC2 ? 2 : 0;
    if (n == 0 || i + n > text.size()) return 0;
    cp = b & (n == 2 ? 0x1F : n == 3 ? 0x0F : 0x07);
    for (std::size_t k = 1; k < n; ++k) {
      const auto c = static_cast<unsigned char>(text[i + k]);
      if ((c & 0xC0) != 0x80) return 0;
      cp = (cp << 6) | (c & 0x3F);
    }
    const bool overlong = (n == 3 && cp < 0x800) || (n == 4 && cp < 0x10000);
    return overlong || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF) ? 0 : n;
  };
  const std::size_t start = text.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;
  for (std::size_t i = start; i < text.size(); ++i) {
    const char c = text[i];
    auto starts = [&](std::string_view q) { return text.substr(i, q.size()) == q; };
    if (high(i) && in != In::code) {
      char32_t cp = 0;
      const std::size_t n = decode(i, cp);
      if (n == 0) {
        bad = i;
        return out;
      }
      const auto u = static_cast<std::uint32_t>(cp);
      out += in == In::comment ? std::string("?")
             : cp > 0xFFFF     ? fmt::format("\\U{:08X}", u)
                               : fmt::format("\\u{:04X}", u);
      i += n - 1;
      continue;
    }
    switch (in) {
      case In::code:
        if (high(i)) {
          bad = i;
          return out;
        }
        if (c == '#') {
          in = In::comment;
        } else if (starts(R"(""")") || starts("'''")) {
          in = c == '"' ? In::multi_basic : In::multi_literal;
          out += R"(""")";
          i += 2;
          continue;
        } else if (c == '"' || c == '\'') {
          in = c == '"' ? In::basic : In::literal;
          out += '"';
          continue;
        }
        break;
      case In::comment:
        if (c == '\n') in = In::code;
        break;
      case In::basic:
      case In::multi_basic:
        if (c == '\\') {  // an escape: its next character is ASCII (a line-ending backslash's whitespace too)
          if (high(i + 1)) {
            bad = i + 1;
            return out;
          }
          out += c;
          if (i + 1 < text.size()) out += text[++i];
          continue;
        }
        if (in == In::multi_basic && starts(R"(""")")) {
          // closed by three quotes of up to five in a row (the first two may be its content)
          std::size_t q = 3;
          while (q < 5 && i + q < text.size() && text[i + q] == '"') ++q;
          out.append(text.substr(i, q));
          i += q - 1;
          in = In::code;
          continue;
        } else if (in == In::basic && (c == '"' || c == '\n')) {  // a newline: toml++ reports the open string
          in = In::code;
        }
        break;
      case In::literal:
      case In::multi_literal:
        if (in == In::multi_literal && starts("'''")) {
          std::size_t q = 3;
          while (q < 5 && i + q < text.size() && text[i + q] == '\'') ++q;
          out.append(q - 3, '\'');
          out += R"(""")";
          i += q - 1;
          in = In::code;
          continue;
        }
        if (in == In::literal && (c == '\'' || c == '\n')) {
          out += c == '\'' ? '"' : '\n';
          in = In::code;
          continue;
        }
        if (c == '\\' || c == '"') out += '\\';  // no escapes in a literal string: its characters as they are
        break;
    }
    out += c;
  }
  return out;
}

}  // namespace

toml::table parse_toml_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(fmt::format("cannot read case file '{}'", path.string()));
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string file = ss.str();
  std::size_t at = 0;
  const std::string text = ascii_toml(file, at);
  if (at != std::string_view::npos) {
    const auto begin = file.begin() + static_cast<std::ptrdiff_t>(at);
    const auto line = std::count(file.begin(), begin, '\n') + 1;
    // The column in characters, as an editor shows it: UTF-8 continuation bytes do not start one.
    const auto column = std::count_if(std::find(std::make_reverse_iterator(begin), file.rend(), '\n').base(), begin,
                                      [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }) + 1;
    throw InputError(fmt::format("{}:{}:{}: a byte outside ASCII (0x{:02x}) where it may not stand: outside a string "
                                 "and a comment, after a backslash, or not UTF-8 (docs/cases.md)",
                                 path.string(), line, column, static_cast<unsigned char>(file[at])));
  }
  try {
    return toml::parse(text, path.string());
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}: {}", position(e.source(), path.string()), e.description()));
  }
}

void apply_override(toml::table& root, std::string_view assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0)
    throw InputError(fmt::format("--set '{}': expected key=value", assignment));
  const std::string key(assignment.substr(0, eq));
  const std::string value(assignment.substr(eq + 1));
  const std::string source = fmt::format("--set {}", assignment);
  // One TOML value, on one line: a newline could otherwise smuggle in a second assignment, silently dropped.
  if (value.find_first_of("\n\r") != std::string::npos)
    throw InputError(fmt::format("--set '{}': the value must be on one line (one --set per key)", key));
  toml::table parsed;
  // A byte outside ASCII outside a string makes it no TOML value: then only a bare word (below) can it be.
  std::size_t bad = 0;
  const std::string text = ascii_toml("v = " + value, bad);
  bool toml_value = bad == std::string_view::npos;
  if (toml_value) {
    try {
      parsed = toml::parse(text, source);
    } catch (const toml::parse_error&) {
      toml_value = false;
    }
  }
  if (!toml_value) {
    // A number beyond the range of a double (1e400) is not a bare word: say what it is.
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    if (!value.empty() && end == value.c_str() + value.size() && errno == ERANGE && std::abs(v) > 1)
      throw InputError(fmt::format("--set {}={}: the number is beyond the range of a double (about 1.8e308)", key,
                                   value));
    const std::string word = ascii_toml("v = \"" + value + "\"", bad);  // a bare word (contact.law=polach) is a string
    if (bad != std::string_view::npos)
      throw InputError(fmt::format("--set {}: '{}' is neither a TOML value nor a bare word (a byte outside ASCII "
                                   "outside a string, after a backslash, or not UTF-8)",
                                   key, value));
    try {
      parsed = toml::parse(word, source);
    } catch (const toml::parse_error& e) {
      throw InputError(fmt::format("--set {}: '{}' is neither a TOML value nor a bare word ({})", key, value,
                                   e.description()));
    }
  }
  toml::table* t = &root;
  std::string_view rest = key;
  for (;;) {
    const auto dot = rest.find('.');
    const std::string part(rest.substr(0, dot));
    if (part.empty()) throw InputError(fmt::format("--set '{}': empty key component", assignment));
    if (dot == std::string_view::npos) {
      t->insert_or_assign(part, std::move(*parsed.get("v")));
      return;
    }
    toml::node* next = t->get(part);
    if (!next) {
      t->insert_or_assign(part, toml::table{});
      next = t->get(part);
    }
    if (!next->is_table())
      throw InputError(fmt::format("--set '{}': '{}' is not a table in the case file", assignment, part));
    t = next->as_table();
    rest = rest.substr(dot + 1);
  }
}

Section::Section(const toml::table& table, std::string path, std::string file)
    : table_(&table), path_(std::move(path)), file_(std::move(file)) {}

bool Section::has(std::string_view key) const { return table_->contains(key); }

std::string Section::where(std::string_view key) const {
  const std::string full = path_.empty() ? std::string(key) : key.empty() ? path_ : fmt::format("{}.{}", path_, key);
  const toml::node* n = key.empty() ? table_ : table_->get(key);
  const std::string pos = position(n ? n->source() : table_->source(), file_);
  return full.empty() ? pos : fmt::format("{}: key '{}'", pos, full);
}

void Section::fail(std::string_view key, std::string_view message) const {
  throw InputError(fmt::format("{}: {}", where(key), message));
}

const toml::node* Section::get(std::string_view key) {
  used_.insert(std::string(key));
  return table_->get(key);
}

double Section::number(std::string_view key, std::string_view unit, std::optional<double> fallback) {
  const toml::node* n = get(key);
  if (!n) {
    if (fallback) return *fallback;
    fail(key, fmt::format("is required (a number in {})", unit.empty() ? "-" : unit));
  }
  if (auto v = n->value<double>(); v && (n->is_floating_point() || n->is_integer())) {
    if (!std::isfinite(*v)) fail(key, fmt::format("= {} {}: must be finite", *v, unit));
    return *v;
  }
  fail(key, fmt::format("= {}: must be a number in {}", describe(*n), unit.empty() ? "-" : unit));
}

double Section::positive(std::string_view key, std::string_view unit, std::optional<double> fallback) {
  const double v = number(key, unit, fallback);
  if (!(v > 0)) fail(key, fmt::format("= {} {}: must be > 0", v, unit));
  return v;
}

double Section::non_negative(std::string_view key, std::string_view unit, std::optional<double> fallback) {
  const double v = number(key, unit, fallback);
  if (v < 0) fail(key, fmt::format("= {} {}: must be >= 0", v, unit));
  return v;
}

double Section::in_range(std::string_view key, std::string_view unit, double lo, double hi,
                         std::optional<double> fallback) {
  const double v = number(key, unit, fallback);
  if (v < lo || v > hi) fail(key, fmt::format("= {} {}: must be in [{}, {}]", v, unit, lo, hi));
  return v;
}

long Section::integer(std::string_view key, std::optional<long> fallback) {
  const toml::node* n = get(key);
  if (!n) {
    if (fallback) return *fallback;
    fail(key, "is required (an integer)");
  }
  if (!n->is_integer()) fail(key, fmt::format("= {}: must be an integer", describe(*n)));
  return static_cast<long>(*n->value<int64_t>());
}

long Section::integer_in(std::string_view key, long lo, long hi, std::optional<long> fallback) {
  const long v = integer(key, fallback);
  if (v < lo || v > hi) fail(key, fmt::format("= {}: must be between {} and {}", v, lo, hi));
  return v;
}

bool Section::boolean(std::string_view key, std::optional<bool> fallback) {
  const toml::node* n = get(key);
  if (!n) {
    if (fallback) return *fallback;
    fail(key, "is required (true or false)");
  }
  if (!n->is_boolean()) fail(key, fmt::format("= {}: must be true or false", describe(*n)));
  return *n->value<bool>();
}

std::string Section::string(std::string_view key, std::optional<std::string> fallback) {
  const toml::node* n = get(key);
  if (!n) {
    if (fallback) return *fallback;
    fail(key, "is required (a string)");
  }
  if (!n->is_string()) fail(key, fmt::format("= {}: must be a string", describe(*n)));
  return std::string(*n->value<std::string_view>());
}

std::string Section::choice(std::string_view key, const std::vector<std::string>& choices,
                            std::optional<std::string> fallback) {
  const std::string v = string(key, std::move(fallback));
  for (const auto& c : choices)
    if (c == v) return v;
  std::string known;
  for (const auto& c : choices) known += (known.empty() ? "" : ", ") + c;
  fail(key, fmt::format("= \"{}\": must be one of {}", v, known));
}

std::vector<double> Section::numbers(std::string_view key, std::string_view unit,
                                     std::optional<std::vector<double>> fallback) {
  const toml::node* n = get(key);
  if (!n) {
    if (fallback) return *fallback;
    fail(key, fmt::format("is required (an array of numbers in {})", unit));
  }
  const toml::array* a = n->as_array();
  if (!a) fail(key, fmt::format("= {}: must be an array of numbers in {}", describe(*n), unit));
  std::vector<double> out;
  for (const toml::node& e : *a) {
    auto v = e.value<double>();
    if (!v || !(e.is_floating_point() || e.is_integer()) || !std::isfinite(*v))
      fail(key, fmt::format("element {}: must be a finite number in {}", describe(e), unit));
    out.push_back(*v);
  }
  return out;
}

std::filesystem::path Section::file_path(std::string_view key, std::optional<std::string> fallback) {
  const std::filesystem::path p = string(key, std::move(fallback));
  if (p.is_absolute() || file_.empty()) return p;
  return std::filesystem::path(file_).parent_path() / p;
}

std::optional<Section> Section::table(std::string_view key) {
  const toml::node* n = get(key);
  if (!n) return std::nullopt;
  if (!n->is_table()) fail(key, fmt::format("= {}: must be a table", describe(*n)));
  return Section(*n->as_table(), path_.empty() ? std::string(key) : fmt::format("{}.{}", path_, key), file_);
}

std::vector<Section> Section::tables(std::string_view key) {
  std::vector<Section> out;
  const toml::node* n = get(key);
  if (!n) return out;
  const toml::array* a = n->as_array();
  if (!a) fail(key, "must be an array of tables ([[...]])");
  int i = 0;
  for (const toml::node& e : *a) {
    if (!e.is_table()) fail(key, "must be an array of tables ([[...]])");
    out.emplace_back(*e.as_table(), fmt::format("{}[{}]", path_.empty() ? std::string(key) : fmt::format("{}.{}", path_, key), i++), file_);
  }
  return out;
}

void Section::finish() const {
  for (const auto& [k, v] : *table_) {
    if (used_.count(k.str()) == 0) {
      std::string known;
      for (const auto& u : used_) known += (known.empty() ? "" : ", ") + u;
      throw InputError(fmt::format("{}: unknown key '{}'{}", position(v.source(), file_),
                                   path_.empty() ? std::string(k.str()) : fmt::format("{}.{}", path_, k.str()),
                                   known.empty() ? "" : fmt::format(" (known here: {})", known)));
    }
  }
}

}  // namespace wheelset::io

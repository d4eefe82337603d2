#pragma once
// Parsing of value lists on the command line: "FROM:TO:N" (N evenly spaced values) or "a,b,c".
#include <string>
#include <vector>

namespace wheelset::cli {

/// A finite number, the whole text; InputError naming the flag and the text otherwise.
double parse_number(const std::string& text, const std::string& flag);
/// "2:35:12" -> 12 values from 2 to 35; "2,15,20" -> those values. Throws InputError naming the flag.
std::vector<double> parse_values(const std::string& text, const std::string& flag);

}  // namespace wheelset::cli

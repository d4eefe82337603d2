#pragma once
// The contact table as a CSV file (columns, units and annotations: docs/geometry.md).

#include <filesystem>
#include <string>
#include <vector>

#include "wheelset/geometry/contact_table.hpp"

namespace wheelset::io {

/// Writes the table (every tabulated point, both limits at a jump) as CSV with a '#' header, atomically; throws
/// IoError.
void write_contact_table(const geometry::ContactTable& table, const std::filesystem::path& path);
/// Reads a table written by write_contact_table() or computed elsewhere (required and optional columns in
/// contact_table_csv_columns()); throws InputError naming the file, line and column.
geometry::ContactTable read_contact_table(const std::filesystem::path& path);

/// Column names, units and meaning of the CSV format, one "name [unit]: meaning" per entry; entries marked
/// "(required)" must be present in a file given to read_contact_table().
std::vector<std::string> contact_table_csv_columns();

}  // namespace wheelset::io

#pragma once

// CSV cells as RFC 4180 has them: names of beams and bodies go into cells and headers, and a
// name may hold a comma, a double quote or a line break.

#include <string>
#include <vector>

namespace ancf {

// `text` as one CSV field: unchanged unless it holds a comma, a double quote, CR or LF; then
// in double quotes, each double quote doubled.
std::string CsvField(const std::string& text);

// The fields joined by commas, each through CsvField, ending in "\n".
std::string CsvRow(const std::vector<std::string>& fields);

}  // namespace ancf

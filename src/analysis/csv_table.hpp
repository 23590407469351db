#pragma once
// Internal to src/analysis: the named columns of the run's CSV tables.
#include <filesystem>
#include <string>
#include <vector>

namespace imd::analysis {

// The named columns of a CSV file as numbers, in the order asked; InputError naming the file and
// line on a missing column, a short row or a field that is not a number (an empty field is NaN).
// The header is the first line; files of earlier versions (the committed results) start with one
// '#' line before it, which is skipped.
std::vector<std::vector<double>> csv_columns(const std::filesystem::path& p,
                                             const std::vector<std::string>& names);

}  // namespace imd::analysis

#pragma once
// JSON files (run.json, summary.json, analysis.json): written and read with nlohmann-json, one
// layout for all of them.
#include <string>

#include <nlohmann/json.hpp>

namespace imd {

// Objects keep their keys in the order they are set, so a file reads top to bottom as written.
using Json = nlohmann::ordered_json;

// The text of `j` as every JSON file of the program has it: two-space indent, a newline at the
// end, numbers as the shortest text that reads back to the same double, NaN and infinities as
// null, control characters escaped, bytes that are not UTF-8 (a command line may hold any)
// replaced by U+FFFD.
std::string json_text(const Json& j);

// json_text(j) as the file `path`, through write_file_atomically.
void write_json_file(const std::string& path, const Json& j);

// The JSON in `text` (from `file`), parsed strictly: a key twice in one object, or anything that
// is not JSON (NaN, a trailing comma, a truncated file), is an InputError naming the file.
Json parse_json(const std::string& text, const std::string& file);
Json read_json_file(const std::string& path);  // IoError when it cannot be read

// The number at `key` of the object `j` from `file`: null is NaN; absent is NaN unless
// `required`; anything else is an InputError naming the file and the key.
double json_number(const Json& j, const std::string& key, const std::string& file, bool required);

}  // namespace imd

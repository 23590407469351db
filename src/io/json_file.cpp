#include "intrudermd/io/json_file.hpp"

#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <vector>

#include "intrudermd/base/errors.hpp"
#include "intrudermd/io/output_file.hpp"

namespace imd {

std::string json_text(const Json& j) { return j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n"; }

void write_json_file(const std::string& path, const Json& j) { write_file_atomically(path, json_text(j)); }

Json parse_json(const std::string& text, const std::string& file) {
  // The keys seen in each object being read, innermost last: nlohmann keeps the last of two
  // equal keys without a word, and a file with one is not a file this program wrote.
  std::vector<std::set<std::string>> open;
  const Json::parser_callback_t check = [&](int, Json::parse_event_t event, Json& parsed) {
    if (event == Json::parse_event_t::object_start) {
      open.emplace_back();
    } else if (event == Json::parse_event_t::object_end) {
      open.pop_back();
    } else if (event == Json::parse_event_t::key) {
      const std::string key = parsed.get<std::string>();
      if (!open.back().insert(key).second)
        throw InputError(file + ": key \"" + key + "\" appears twice in one object");
    }
    return true;
  };
  try {
    return Json::parse(text, check);
  } catch (const Json::parse_error& e) { throw InputError(file + ": not valid JSON (" + e.what() + ")"); }
}

Json read_json_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path + ": cannot read");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw IoError(path + ": reading failed");
  return parse_json(text.str(), path);
}

double json_number(const Json& j, const std::string& key, const std::string& file, bool required) {
  const auto it = j.find(key);
  if (it == j.end()) {
    if (required) throw InputError(file + ": no key \"" + key + "\"");
    return std::numeric_limits<double>::quiet_NaN();
  }
  if (it->is_null()) return std::numeric_limits<double>::quiet_NaN();
  if (!it->is_number()) throw InputError(file + ": key \"" + key + "\" is not a number (" + it->dump() + ")");
  return it->get<double>();
}

}  // namespace imd

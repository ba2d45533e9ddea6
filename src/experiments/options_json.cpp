/// Declared options as JSON text (include/chargenav/experiments/options_json.hpp).
#include "chargenav/experiments/options_json.hpp"

#include "sim/option_json.hpp"

namespace chargenav {

std::string search_options_json(const SearchOptions& o) {
  nlohmann::json j = options_to_json(search_option_set(), o);
  j["effective_corner_rule"] = std::string(to_string(effective_corner_rule(o)));
  return j.dump();
}

}  // namespace chargenav

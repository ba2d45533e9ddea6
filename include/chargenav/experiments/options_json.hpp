#pragma once
/// Declared options as JSON text, for programs that write JSON without linking the
/// library's JSON internals (the CLI's `plan --json`, `compare --json`, the report's
/// settings line). The keys are the declared names (search_option_set(), the scenario
/// files' spelling), nested at the dots; +infinity is written "inf". The installed
/// headers do not depend on nlohmann json, so the text is returned as one line.
#include <string>

#include "chargenav/search/planner.hpp"

namespace chargenav {

/// Every declared SearchOptions option of `o` on the JSON surface, plus
/// "effective_corner_rule" (effective_corner_rule(o)), as one line of JSON.
std::string search_options_json(const SearchOptions& o);

}  // namespace chargenav

#pragma once
/// Private: the components of a declared option's dotted name ("a.b.c" -> a, b, c),
/// for the YAML reader and the JSON of declared options.
#include <string>
#include <vector>

namespace chargenav::detail {

inline std::vector<std::string> split_option_path(const std::string& name) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (std::size_t dot = name.find('.'); dot != std::string::npos; dot = name.find('.', start)) {
    parts.push_back(name.substr(start, dot - start));
    start = dot + 1;
  }
  parts.push_back(name.substr(start));
  return parts;
}

}  // namespace chargenav::detail

#include "yaml_reader.hpp"

#include "option_path.hpp"

#include <cmath>
#include <set>
#include <sstream>

namespace chargenav::detail {

namespace {

bool starts_with(const std::string& s, const std::string& prefix) { return s.compare(0, prefix.size(), prefix) == 0; }

}  // namespace

int YamlReader::line_of(const YAML::Node& n) {
  if (!n.IsDefined()) return 0;
  const YAML::Mark m = n.Mark();
  return m.line >= 0 ? m.line + 1 : 0;
}

void YamlReader::fail(const YAML::Node& n, const std::string& field, const std::string& what) const {
  throw ParseError(file_, line_of(n), "field '" + field + "': " + what);
}

void YamlReader::keys(const YAML::Node& n, const std::string& path, const std::vector<std::string>& allowed) const {
  if (!n.IsMap()) fail(n, path, "expected a mapping (key: value lines)");
  std::set<std::string> seen;
  for (auto it = n.begin(); it != n.end(); ++it) {
    const YAML::Node k = it->first;
    if (!k.IsScalar()) fail(k, path, "keys must be plain names");
    const std::string key = k.Scalar();
    const std::string full = join_option_path(path, key);
    bool ok = false;
    for (const std::string& a : allowed) ok = ok || key == a;
    if (!ok) {
      std::string list;
      for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(k, full, "unknown field; expected one of: " + list);
    }
    if (!seen.insert(key).second) fail(k, full, "given twice");
  }
}

std::string YamlReader::scalar(const YAML::Node& n, const std::string& path, const std::string& what) const {
  if (!n.IsDefined() || n.IsNull()) fail(n, path, "expected " + what + ", got nothing");
  if (!n.IsScalar()) fail(n, path, "expected " + what + ", got a list or mapping");
  return n.Scalar();
}

double YamlReader::number(const YAML::Node& n, const std::string& path) const {
  OptionSpec spec;
  spec.kind = OptionKind::real;
  const std::string s = scalar(n, path, "a number");
  try {
    return std::get<double>(spec.parse(s, path));
  } catch (const InvalidInput& e) {
    fail(n, path, std::string(e.what()).substr(path.size() + 2));
  }
}

double YamlReader::number_in(const YAML::Node& n, const std::string& path, double lo, double hi,
                             const char* desc) const {
  const double v = number(n, path);
  if (!(v >= lo && v <= hi)) fail(n, path, std::string("expected ") + desc + ", got " + format_option_number(v));
  return v;
}

double YamlReader::positive(const YAML::Node& n, const std::string& path) const {
  const double v = number(n, path);
  if (!(v > 0.0)) fail(n, path, "expected a positive number, got " + format_option_number(v));
  return v;
}

double YamlReader::non_negative(const YAML::Node& n, const std::string& path) const {
  const double v = number(n, path);
  if (!(v >= 0.0)) fail(n, path, "expected a non-negative number, got " + format_option_number(v));
  return v;
}

long long YamlReader::integer(const YAML::Node& n, const std::string& path, long long lo, long long hi) const {
  OptionSpec spec;
  spec.kind = OptionKind::integer;
  spec.bounds = OptionBounds::closed(static_cast<double>(lo), static_cast<double>(hi));
  const std::string s = scalar(n, path, "an integer");
  try {
    const OptionValue v = spec.parse(s, path);
    spec.check(v, path);
    return std::get<long long>(v);
  } catch (const InvalidInput& e) {
    fail(n, path, std::string(e.what()).substr(path.size() + 2));
  }
}

std::string YamlReader::choice(const YAML::Node& n, const std::string& path,
                               const std::vector<std::string>& options) const {
  OptionSpec spec;
  spec.kind = OptionKind::choice;
  spec.choices = options;
  const std::string s = scalar(n, path, "a name");
  try {
    spec.check(s, path);
  } catch (const InvalidInput& e) {
    fail(n, path, std::string(e.what()).substr(path.size() + 2));
  }
  return s;
}

std::vector<double> YamlReader::numbers(const YAML::Node& n, const std::string& path, std::size_t count) const {
  if (!n.IsSequence() || n.size() != count)
    fail(n, path, "expected a list of " + std::to_string(count) + " numbers, e.g. [" +
                      std::string(count == 2 ? "1.0, 2.0" : "1.0, 2.0, 3.0, 4.0") + "]");
  std::vector<double> v;
  for (std::size_t i = 0; i < count; ++i) v.push_back(number(n[i], path + "[" + std::to_string(i) + "]"));
  return v;
}

namespace {

/// The node at the dotted path `name` under `n` (each level a map), else an undefined node.
YAML::Node node_at(const YAML::Node& n, const std::string& name) {
  std::vector<YAML::Node> chain{n};  // NB: copies, never Node::operator= (it rewrites the tree)
  for (const std::string& part : split_option_path(name)) {
    const YAML::Node& cur = chain.back();
    if (!cur.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node next = cur[part];
    if (!next) return YAML::Node(YAML::NodeType::Undefined);
    chain.push_back(next);
  }
  return chain.back();
}

}  // namespace

std::vector<OptionAssignment> YamlReader::declared(const YAML::Node& n, const std::string& path,
                                                   const std::vector<const OptionSpec*>& specs,
                                                   const std::vector<std::string>& extra) const {
  // 1. The keys of every level: the next components of the declared names (and `extra`
  //    at the top), each sub-level a mapping.
  struct Level {
    YAML::Node node;
    std::string path, prefix;
  };
  std::vector<Level> pending{{n, path, ""}};
  while (!pending.empty()) {
    const Level lv = pending.back();
    pending.pop_back();
    std::vector<std::string> allowed = lv.prefix.empty() ? extra : std::vector<std::string>{};
    std::vector<std::string> sublevels;
    for (const OptionSpec* s : specs)
      for (const std::string* spelling : {&s->name, &s->alias}) {
        if (spelling->empty() || !starts_with(*spelling, lv.prefix)) continue;
        const std::string rest = spelling->substr(lv.prefix.size());
        const std::string key = rest.substr(0, rest.find('.'));
        bool have = false;
        for (const std::string& a : allowed) have = have || a == key;
        if (!have) allowed.push_back(key);
        if (rest.find('.') != std::string::npos) {
          bool sub = false;
          for (const std::string& a : sublevels) sub = sub || a == key;
          if (!sub) sublevels.push_back(key);
        }
      }
    keys(lv.node, lv.path, allowed);
    for (const std::string& k : sublevels)
      if (const YAML::Node c = lv.node[k]) pending.push_back({c, join_option_path(lv.path, k), lv.prefix + k + "."});
  }
  // 2. Each declared value present (by its name or its alias, not both), parsed and
  //    checked at its own line.
  std::vector<OptionAssignment> out;
  for (const OptionSpec* s : specs) {
    const YAML::Node by_name = node_at(n, s->name);
    const YAML::Node by_alias = s->alias.empty() ? YAML::Node(YAML::NodeType::Undefined) : node_at(n, s->alias);
    const bool name_set = by_name && by_name.Tag() == kSettingTag, alias_set = by_alias && by_alias.Tag() == kSettingTag;
    if (by_name && by_alias && name_set == alias_set)
      fail(by_alias, join_option_path(path, s->alias),
           "expected either it or its other name " + join_option_path(path, s->name) + ", got both");
    if (!by_name && !by_alias) continue;
    const bool use_name = by_name && (!by_alias || name_set);
    const YAML::Node& leaf = use_name ? by_name : by_alias;
    const std::string full = join_option_path(path, use_name ? s->name : s->alias);
    const std::string text = scalar(leaf, full, s->expectation());
    try {
      OptionValue v = s->parse(text, full);
      s->check(v, full);
      out.emplace_back(s->name, std::move(v));
    } catch (const InvalidInput& e) {
      fail(leaf, full, std::string(e.what()).substr(full.size() + 2));
    }
  }
  return out;
}

}  // namespace chargenav::detail

/// The registry of planners (search/planner_registry.hpp): the built-in rows
/// (planner_rows.cpp) and the rows a program adds.
#include "chargenav/search/planner_registry.hpp"

#include <deque>
#include <mutex>
#include <string>

#include "chargenav/core/error.hpp"
#include "chargenav/core/options.hpp"

namespace chargenav {

namespace {

constexpr PlannerKind kBuiltins[] = {PlannerKind::traditional, PlannerKind::improved, PlannerKind::dijkstra,
                                     PlannerKind::reference8, PlannerKind::jps};

/// The rows added by add(): a deque, so a row's address never changes.
struct AddedRows {
  mutable std::mutex mutex;
  std::deque<PlannerRow> rows;
};

AddedRows& added() {
  static AddedRows a;
  return a;
}

}  // namespace

PlannerRegistry& PlannerRegistry::instance() {
  static PlannerRegistry r;
  return r;
}

const PlannerRow& PlannerRegistry::add(PlannerRow row) {
  if (row.name.empty()) throw InvalidInput("PlannerRegistry::add: a planner needs a name");
  if (!row.run) throw InvalidInput("PlannerRegistry::add: planner '" + row.name + "' has no run function");
  AddedRows& a = added();
  const std::lock_guard lock(a.mutex);  // NB: the name checked and added under one lock
  bool taken = false;
  for (const PlannerKind k : kBuiltins) taken = taken || builtin(k).name == row.name;
  for (const PlannerRow& r : a.rows) taken = taken || r.name == row.name;
  if (taken) throw InvalidInput("PlannerRegistry::add: a planner named '" + row.name + "' is already registered");
  return a.rows.emplace_back(std::move(row));
}

const PlannerRow* PlannerRegistry::find(std::string_view name) const {
  for (const PlannerKind k : kBuiltins)
    if (builtin(k).name == name) return &builtin(k);
  const AddedRows& a = added();
  const std::lock_guard lock(a.mutex);
  for (const PlannerRow& r : a.rows)
    if (r.name == name) return &r;
  return nullptr;
}

const PlannerRow& PlannerRegistry::row_for(const SearchOptions& opt) const {
  if (opt.registered_planner.empty()) return builtin(opt.planner);
  if (const PlannerRow* r = find(opt.registered_planner)) return *r;
  std::string list;
  for (const std::string& n : names()) list += (list.empty() ? "" : ", ") + n;
  option_error("search.registered_planner", "a registered planner (" + list + ")", "'" + opt.registered_planner + "'");
}

std::vector<std::string> PlannerRegistry::names() const {
  std::vector<std::string> out;
  for (const PlannerKind k : kBuiltins) out.push_back(builtin(k).name);
  const AddedRows& a = added();
  const std::lock_guard lock(a.mutex);
  for (const PlannerRow& r : a.rows) out.push_back(r.name);
  return out;
}

const PlannerRow& planner_row(const SearchOptions& opt) { return PlannerRegistry::instance().row_for(opt); }

SearchOptions registered_options(std::string_view name, bool paper) {
  const PlannerRow* row = PlannerRegistry::instance().find(name);
  if (row == nullptr) {
    SearchOptions probe;
    probe.registered_planner = std::string(name);
    (void)planner_row(probe);  // throws, naming the registered planners
  }
  SearchOptions o = row->defaults ? row->defaults(paper) : SearchOptions{};
  o.registered_planner = row->name;
  for (const PlannerKind k : kBuiltins)
    if (&PlannerRegistry::builtin(k) == row) o.registered_planner.clear();  // a built-in: selected by `planner`
  return o;
}

bool needs_obstacle_fields(const SearchOptions& opt) { return planner_row(opt).needs_fields; }

}  // namespace chargenav

/// `chargenav scen MAP SCEN [--planner traditional|dijkstra|jps]`: every problem of a
/// MovingAI scenario file with an optimal planner under the MovingAI rule
/// (8-connected, no corner cutting; octile A* by default), each length checked
/// against the file's optimal length within the file's printed precision.
#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>

#include "chargenav/core/error.hpp"
#include "chargenav/search/movingai_scen.hpp"
#include "cli_common.hpp"

namespace chargenav::cli {

namespace {
struct ScenArgs {
  MapArgs map;
  std::string scen;
  std::string planner = "traditional";
  std::size_t stride = 1;
  std::size_t max_problems = 0;
  bool json = false;
};

int run_scen(const ScenArgs& a) {
  const LoadedMap map = a.map.load();
  const std::vector<ScenProblem> problems = load_scenarios(a.scen);
  ScenRunOptions opt;
  opt.search = scen_search_options(parse_planner_kind(a.planner));
  opt.stride = a.stride;
  opt.max_problems = a.max_problems;
  const ScenRunResult r = run_scenario(map.grid, problems, opt);
  if (a.json) {
    nlohmann::json mism = nlohmann::json::array();
    for (const auto& m : r.mismatches) {
      mism.push_back({{"line", m.line}, {"expected", m.expected}, {"got", num(m.got)},
                      {"tolerance", m.tolerance}, {"detail", m.detail}});
    }
    std::cout << nlohmann::json{{"map", map.source},
                                {"scen", a.scen},
                                {"planner", a.planner},
                                {"problems", r.problems},
                                {"mismatches", r.mismatches.size()},
                                {"mismatch_details", mism},
                                {"total_time_s", r.total_time_s},
                                {"search_time_s", r.search_time_s},
                                {"expanded_total", r.expanded},
                                {"expansions_per_s", r.expansions_per_s}}
                     .dump()
              << "\n";
  } else {
    std::cout << "map:  " << describe_map(map) << "\n"
              << "scen: " << a.scen << "\n"
              << "planner: " << a.planner << " (8-connected, no corner cutting)\n";
    Table t({"problems", "mismatches", "total time s", "search time s", "expanded", "expansions/s"});
    t.row({std::to_string(r.problems), std::to_string(r.mismatches.size()), fmt(r.total_time_s, 3),
           fmt(r.search_time_s, 3), std::to_string(r.expanded), fmt(r.expansions_per_s / 1e6, 2) + " M"});
    std::cout << t.str();
    for (const auto& m : r.mismatches) std::cout << "mismatch: " << m.detail << "\n";
  }
  return r.mismatches.empty() ? kExitOk : kExitNoPath;
}
}  // namespace

Action add_scen_command(CLI::App& app) {
  auto a = std::make_shared<ScenArgs>();
  CLI::App* sub = app.add_subcommand(
      "scen", "Run every problem of a MovingAI .scen file and check each length against its optimum");
  a->map.add(*sub);
  sub->add_option("scen", a->scen, "MovingAI scenario file (.scen)")->required();
  sub->add_option("--planner", a->planner,
                  "A planner whose lengths are optimal: traditional (octile A*), dijkstra, jps (Jump Point Search)")
      ->check(CLI::IsMember({"traditional", "dijkstra", "jps"}))
      ->capture_default_str();
  sub->add_option("--stride", a->stride, "Run every N-th problem only")->check(CLI::PositiveNumber)->capture_default_str();
  sub->add_option("--max-problems", a->max_problems, "Run at most N problems (0 = all)")->capture_default_str();
  sub->add_flag("--json", a->json, "Print one JSON object (problems, mismatches, total_time_s, expanded_total, ...)");
  return [a] { return run_scen(*a); };
}

}  // namespace chargenav::cli

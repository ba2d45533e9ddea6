/// `chargenav sweep --out DIR`: every planner over many seeded random maps per
/// (size, obstacle density), and the fused presets over many seeds of the
/// moving-obstacle scenarios, in parallel; writes CSV tables, a Markdown summary
/// and metric-vs-density charts (docs/sweep.md). The statistics live in the
/// library (experiments/sweep.hpp); this file parses, runs and reports.
#include <CLI/CLI.hpp>

#include <chrono>
#include <climits>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>
#include <type_traits>

#include "chargenav/core/error.hpp"
#include "chargenav/experiments/ablation.hpp"
#include "chargenav/experiments/sweep.hpp"
#include "chargenav/experiments/sweep_report.hpp"
#include "chargenav/sim/scenario.hpp"
#include "cli_common.hpp"
#include "cmd_merge.hpp"

namespace chargenav::cli {

namespace {
struct SweepArgs {
  std::string out;
  std::optional<std::string> sizes, densities, planners, charts;
  std::optional<int> maps, threads, episodes;
  std::uint64_t seed = 1;
  std::vector<std::string> scenarios;
  std::string realism;  ///< --realism LEVEL: realism.level=LEVEL on every --scenario (as simulate's)
  bool quick = false;
  bool quiet = false;
  bool no_png = false, no_svg = false;
  int chart_size = 0;
  double confidence = 0.95;
  double min_pair_share = 0.5;
  PlannerArgs planner;
  MetricArgs metrics;
  SweepClusterArgs cluster;  ///< --shard, --slurm (cmd_merge.cpp)
};

std::vector<std::string> split_list(const std::string& text, const std::string& flag) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream in(text);
  while (std::getline(in, cur, ',')) {
    const auto a = cur.find_first_not_of(" \t");
    const auto b = cur.find_last_not_of(" \t");
    if (a == std::string::npos) throw InvalidInput(flag + ": empty item in '" + text + "'");
    out.push_back(cur.substr(a, b - a + 1));
  }
  if (out.empty()) throw InvalidInput(flag + ": the list is empty (expected comma-separated values)");
  return out;
}

/// The comma-separated list of `flag` as T (int: whole numbers; double: finite numbers).
template <class T>
std::vector<T> parse_list(const std::string& text, const std::string& flag) {
  std::vector<T> out;
  for (const std::string& s : split_list(text, flag)) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::is_integral_v<T> ? static_cast<double>(std::stol(s, &used)) : std::stod(s, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    const bool ok = std::is_integral_v<T> ? v >= INT32_MIN && v <= INT32_MAX : std::isfinite(v);
    if (used == 0 || used != s.size() || !ok) {
      throw InvalidInput(flag + ": '" + s + "' is not a " + (std::is_integral_v<T> ? "whole" : "finite") + " number");
    }
    out.push_back(static_cast<T>(v));
  }
  return out;
}

int run_sweep_command(const SweepArgs& a) {
  // 1. The configuration: --quick or the moderate default, then the flags.
  SweepConfig cfg = a.quick ? quick_sweep_config() : moderate_sweep_config();
  if (a.sizes) cfg.sizes = parse_list<int>(*a.sizes, "--sizes");
  if (a.densities) cfg.densities = parse_list<double>(*a.densities, "--densities");
  if (a.maps) {
    if (*a.maps < 1) throw InvalidInput("--maps must be >= 1, got " + std::to_string(*a.maps));
    cfg.maps_per_cell = *a.maps;
  }
  if (a.threads) {
    if (*a.threads < 1) throw InvalidInput("--threads must be >= 1, got " + std::to_string(*a.threads));
    cfg.threads = *a.threads;
  } else {
    cfg.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  }
  cfg.seed = a.seed;
  cfg.confidence = a.confidence;
  cfg.min_pair_share = a.min_pair_share;
  std::vector<std::string> names = {"traditional", "improved", "bezier", "dijkstra", "reference8"};
  if (a.planners) names = split_list(*a.planners, "--planners");
  cfg.planners.clear();
  for (const std::string& n : names) {
    if (n == "ablation") {  // NB: the 21 A* ablation variants keep their own options (ablation.hpp)
      for (const AblationVariant& v : astar_ablation_variants()) cfg.planners.push_back({v.name, v.search, false});
      continue;
    }
    SweepPlanner p = sweep_planner(n);
    p.search = a.planner.options_for(n == "bezier" ? PlannerKind::improved : p.search.planner);
    cfg.planners.push_back(std::move(p));
  }
  MetricArgs metrics = a.metrics;
  metrics.robot_radius = a.planner.planning_radius();
  cfg.metrics = metrics.options();
  cfg.collision_radius_m = a.metrics.cr_radius ? *a.metrics.cr_radius : -1.0;
  if (a.metrics.cr_radius && *a.metrics.cr_radius < 0.0) {
    throw InvalidInput("--cr-radius must be >= 0, got " + fmt(*a.metrics.cr_radius, 3));
  }
  // NB: as `simulate --realism`: the setting realism.level=LEVEL, before any other setting,
  // so the scenario file's own realism.* keys still override the level's fields.
  ScenarioLoadOptions lo;
  if (!a.realism.empty()) lo.settings.push_back("realism.level=" + a.realism);
  for (const std::string& f : a.scenarios) cfg.scenarios.push_back(load_scenario(f, lo));
  if (!a.realism.empty() && a.scenarios.empty()) throw InvalidInput("--realism needs at least one --scenario FILE");
  if (a.episodes) {
    if (*a.episodes < 1) throw InvalidInput("--episodes must be >= 1, got " + std::to_string(*a.episodes));
    if (a.scenarios.empty()) throw InvalidInput("--episodes needs at least one --scenario FILE");
  }
  if (a.episodes) cfg.episodes_per_scenario = *a.episodes;
  SweepOutputOptions out;
  out.png = !a.no_png;
  out.svg = !a.no_svg;
  out.chart_size = a.chart_size;
  if (a.charts) {
    out.charts.clear();
    for (const std::string& m : split_list(*a.charts, "--charts")) out.charts.push_back(parse_sweep_metric(m));
  }
  cfg.validate();
  {
    // NB: fail before the run, not after it, when the output cannot be a directory.
    std::error_code ec;
    if (std::filesystem::exists(a.out, ec) && !std::filesystem::is_directory(a.out, ec)) {
      throw InvalidInput("--out " + a.out + " exists and is not a directory");
    }
  }
  if (a.chart_size > 0 && std::find(cfg.sizes.begin(), cfg.sizes.end(), a.chart_size) == cfg.sizes.end()) {
    throw InvalidInput("--chart-size " + std::to_string(a.chart_size) + " is not one of --sizes");
  }

  // 2. Progress on stderr: at most about two lines a second, and the last one.
  auto last = std::chrono::steady_clock::now() - std::chrono::seconds(10);
  if (!a.quiet) {
    cfg.progress = [&last](const SweepProgress& p) {
      const auto now = std::chrono::steady_clock::now();
      if (p.done != p.total && now - last < std::chrono::milliseconds(500)) return;
      last = now;
      std::cerr << "sweep: " << p.done << "/" << p.total << " ("
                << fmt(100.0 * static_cast<double>(p.done) / static_cast<double>(p.total), 0) << " %) "
                << p.item << ", " << fmt(p.elapsed_s, 1) << " s\n";
    };
    std::cerr << "sweep: " << cfg.sizes.size() << " sizes x " << cfg.densities.size() << " densities x "
              << cfg.maps_per_cell << " maps x " << cfg.planners.size() << " planners";
    if (cfg.episodes_per_scenario > 0 && !cfg.scenarios.empty()) {
      std::cerr << ", " << cfg.scenarios.size() << " scenario(s) x " << cfg.episodes_per_scenario << " seeds x "
                << cfg.presets.size() << " presets";
    }
    std::cerr << " on " << cfg.threads << " threads\n";
  }
  if (a.cluster.given()) return run_sweep_cluster(cfg, out, a.out, a.threads, a.scenarios, a.cluster);

  // 3. Run, then write (nothing is written unless the whole sweep succeeded).
  const SweepResult r = run_sweep(cfg);
  for (const std::string& w : r.warnings) std::cerr << "sweep: warning: " << w << "\n";
  const std::vector<std::string> files = write_sweep_outputs(r, a.out, out);

  // 4. The pooled comparisons on stdout.
  Table t({"a vs b", "maps", "a clearance >= b", "a CR <= b", "mean d clearance m", "mean d CR %"});
  for (const auto& p : r.paired) {
    if (p.size != 0) continue;
    auto prop = [](const ProportionCi& c) {
      return c.n == 0 ? std::string("-")
                      : fmt(100.0 * c.p, 1) + " % [" + fmt(100.0 * c.lo, 1) + ", " + fmt(100.0 * c.hi, 1) + "]";
    };
    auto ci = [](const MeanCi& c, double s, int prec) {
      if (c.n == 0) return std::string("-");
      return fmt(s * c.mean, prec) + (std::isfinite(c.half_width) ? " ± " + fmt(s * c.half_width, prec) : "");
    };
    t.row({p.a + " vs " + p.b, std::to_string(p.n), prop(p.clearance_ge), prop(p.collision_le),
           ci(p.d_min_clearance_m, 1.0, 3), ci(p.d_collision_rate, 100.0, 2)});
  }
  std::cout << "sweep: " << r.maps.size() << " map rows, " << r.episodes.size() << " episodes, " << r.threads_used
            << " threads, " << fmt(r.wall_time_s, 1) << " s\n";
  if (!r.paired.empty()) std::cout << t.str();
  for (const auto& e : r.episode_summary) {
    std::cout << e.scenario << " " << to_string(e.preset) << ": success " << e.success.successes << "/" << e.n
              << ", collided " << e.collided.successes << "/" << e.n << "\n";
  }
  std::cout << "wrote " << files.size() << " files to " << a.out << " (summary: sweep_summary.md)\n";
  return kExitOk;
}
}  // namespace

Action add_sweep_command(CLI::App& app) {
  auto a = std::make_shared<SweepArgs>();
  CLI::App* sub = app.add_subcommand(
      "sweep", "Every planner over many seeded random maps (and the fused presets over scenario seeds), with CIs");
  sub->add_option("--out", a->out, "Output directory (created if missing)")->required();
  sub->add_option("--sizes", a->sizes, "Map sides in cells, comma-separated (default 20,50,100,200; --quick 10,20)");
  sub->add_option("--densities", a->densities,
                  "Obstacle shares in [0, 0.9), comma-separated (default 0.1,0.2,0.3,0.4; --quick 0.1,0.3)");
  sub->add_option("--maps", a->maps, "Maps per (size, density), >= 1 (default 20; --quick 3)");
  sub->add_option("--seed", a->seed, "Master seed of every map and episode")->capture_default_str();
  sub->add_option("--threads", a->threads, "Worker threads, >= 1 (default: one per core)");
  sub->add_option("--planners", a->planners,
                  "Comma-separated rows: traditional, improved, bezier (improved + smoothing), dijkstra, reference8 "
                  "(default all), ablation (the 21 A* ablation variants)");
  sub->add_option("--scenario", a->scenarios, "Moving-obstacle scenario YAML for the fused presets (repeatable)");
  sub->add_option("--realism", a->realism,
                  "ideal | realistic | harsh: the robot's perception and imperfections in the --scenario episodes "
                  "(docs/simulation.md, Realism); as simulate's --realism, the setting realism.level=LEVEL")
      ->check(CLI::IsMember({"ideal", "realistic", "harsh"}));
  sub->add_option("--episodes", a->episodes, "Seeds per scenario, each run with both presets (default 10; --quick 2)");
  sub->add_flag("--quick", a->quick, "A seconds-long sweep (sizes 10,20, densities 0.1,0.3, 3 maps)");
  sub->add_option("--confidence", a->confidence, "Level of every interval, in (0, 1)")->capture_default_str();
  sub->add_option("--min-pair-share", a->min_pair_share,
                  "Start and goal at least this share of the largest Manhattan distance apart, in [0, 1]")
      ->capture_default_str();
  sub->add_option("--charts", a->charts,
                  "Chart metrics, comma-separated: length_ratio, length, min_clearance, collision_rate, search_time, "
                  "expanded, turning_points, max_curvature, found_rate");
  sub->add_option("--chart-size", a->chart_size, "Plot only this map size (default 0: one panel per size)")
      ->capture_default_str();
  sub->add_flag("--no-png", a->no_png, "Do not write PNG charts");
  sub->add_flag("--no-svg", a->no_svg, "Do not write SVG charts");
  sub->add_flag("--quiet", a->quiet, "No progress lines on stderr");
  a->planner.reading = "paper";  // NB: the sweep tests the paper's claims on its kind of grid
  a->planner.add(*sub, /*with_planner_flag=*/false);
  a->metrics.add(*sub);
  add_sweep_cluster_options(*sub, a->cluster);
  return [a] { return run_sweep_command(*a); };
}

}  // namespace chargenav::cli

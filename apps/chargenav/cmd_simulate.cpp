/// `chargenav simulate SCENARIO [--preset VARIANT] [--seed N] [--trace FILE]
///                     [--json] [--compare [--markdown]] [--runs N]`
///
/// Runs closed-loop episodes of the fused planner (docs/simulation.md) and prints their
/// metrics (VARIANT: traditional, improved or one of the scenario's own variants,
/// docs/scenarios.md); --compare runs both presets and prints a table shaped like the paper's
/// Table 5 (path length, time) with the other metrics beside it.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "chargenav/core/atomic_file.hpp"
#include "chargenav/core/error.hpp"
#include "chargenav/experiments/episode_figure.hpp"
#include "chargenav/experiments/run_summary.hpp"
#include "chargenav/render/figure.hpp"
#include "chargenav/render/viewer.hpp"
#include "chargenav/sim/episode.hpp"
#include "chargenav/sim/scenario.hpp"
#include "cli_common.hpp"

namespace chargenav::cli {

namespace {

struct SimulateArgs {
  std::string scenario;
  std::optional<std::string> preset;
  std::optional<std::uint64_t> seed;
  std::optional<std::string> trace;
  std::optional<std::string> viewer;
  std::optional<std::string> figure;
  int runs = 1;
  int trace_candidates = TraceOptions{}.max_candidates;
  std::string shared_data;
  std::vector<std::string> settings;  ///< --set NAME=VALUE (ScenarioLoadOptions::settings)
  std::string realism;                ///< --realism LEVEL: realism.level=LEVEL before the --set settings
  bool compare = false;
  bool json = false;
  bool markdown = false;
};

/// FILE.json -> FILE.<variant>.json (for --compare --trace).
std::string trace_path_for(const std::string& path, const std::string& variant) {
  std::filesystem::path f(path);
  const std::string ext = f.has_extension() ? f.extension().string() : ".json";
  f.replace_extension();
  return f.string() + "." + variant + ext;
}

nlohmann::json result_json(const Scenario& sc, const EpisodeResult& r) {
  nlohmann::json j = nlohmann::json::parse(episode_result_json_text(r));
  j["scenario"] = sc.name;
  j["scenario_file"] = sc.source;
  return j;
}

std::vector<EpisodeResult> run_variant(const SimulateArgs& a, const Scenario& sc, const FusionVariant& v,
                                       std::uint64_t seed0) {
  std::vector<EpisodeResult> out;
  const TraceOptions topt{a.trace_candidates, TraceOptions{}.pose_stride, TraceOptions{}.decimals};
  for (int k = 0; k < a.runs; ++k) {
    EpisodeTrace trace;
    const bool want = a.trace || a.viewer || a.figure;
    out.push_back(run_episode(sc, v, seed0 + static_cast<std::uint64_t>(k), want ? &trace : nullptr, topt));
    if (a.trace || a.viewer) {
      const std::string j = episode_trace_json(trace);  // the JSON only at the edge, written once
      if (a.trace) write_file_atomic(a.compare ? trace_path_for(*a.trace, v.name) : *a.trace, j + "\n");
      if (a.viewer) write_viewer(j, a.compare ? trace_path_for(*a.viewer, v.name) : *a.viewer);
    }
    if (a.figure) {
      const GridMap truth = sc.truth();
      render_figure(episode_figure(trace, truth, sc.name + ": " + v.name + " A* & DWA"),
                    a.compare ? trace_path_for(*a.figure, v.name) : *a.figure);
    }
  }
  return out;
}

int run_simulate(const SimulateArgs& a) {
  if (a.runs < 1) throw InvalidInput("--runs: expected >= 1");
  if ((a.trace || a.viewer || a.figure) && a.runs != 1)
    throw InvalidInput("--trace, --viewer and --figure record one episode: use them with --runs 1");
  ScenarioLoadOptions lo;
  lo.shared_data_dir = a.shared_data;
  // NB: the level first, so a --set realism.* after it overrides one of its fields.
  if (!a.realism.empty()) lo.settings.push_back("realism.level=" + a.realism);
  lo.settings.insert(lo.settings.end(), a.settings.begin(), a.settings.end());
  const Scenario sc = load_scenario(a.scenario, lo);
  const std::uint64_t seed0 = a.seed.value_or(sc.seed);

  if (!a.compare) {
    const FusionVariant& v = sc.variant(a.preset ? *a.preset : sc.default_variant);  // unknown: InvalidInput
    const std::vector<EpisodeResult> rs = run_variant(a, sc, v, seed0);
    bool all_ok = true;
    for (const EpisodeResult& r : rs) all_ok = all_ok && r.success;
    if (a.json) {
      if (rs.size() == 1) {
        std::cout << result_json(sc, rs.front()).dump() << "\n";
      } else {
        nlohmann::json arr = nlohmann::json::array();
        for (const EpisodeResult& r : rs) arr.push_back(result_json(sc, r));
        std::cout << nlohmann::json{{"scenario", sc.name}, {"runs", arr}}.dump() << "\n";
      }
      return all_ok ? kExitOk : kExitNoPath;
    }
    std::cout << "scenario: " << sc.name << " (" << sc.source << ")\n"
              << "preset:   " << v.name << "   seed: " << seed0
              << (rs.size() > 1 ? " .. " + std::to_string(seed0 + rs.size() - 1) : std::string()) << "\n";
    if (rs.size() == 1) {
      const EpisodeResult& r = rs.front();
      Table t({"metric", "value"});
      add_field_rows(t, r);  // NB: every field of the JSON, under its name (for_each_field)
      std::cout << t.str();
    } else {
      Table t({"seed", "outcome", "collisions", "length_m", "time_s", "min_clearance_m", "replans"});
      const EpisodeRunsSummary s = summarize_runs(rs);
      for (const EpisodeResult& r : rs) {
        t.row({std::to_string(r.seed), std::string(to_string(r.outcome)), std::to_string(r.collisions),
               fmt(r.travel_length_m), fmt(r.travel_time_s, 2), fmt(r.min_clearance_m), std::to_string(r.replans)});
      }
      std::cout << t.str() << "success " << s.successes << "/" << s.runs << ", collisions " << s.collisions
                << ", mean length " << fmt(s.mean_length_m()) << " m and time " << fmt(s.mean_time_s(), 2)
                << " s over the successful runs\n";
    }
    return all_ok ? kExitOk : kExitNoPath;
  }

  // --compare: both presets, same seeds.
  if (a.preset) throw InvalidInput("--compare runs both presets: drop --preset");
  const std::vector<EpisodeResult> tr = run_variant(a, sc, sc.variant("traditional"), seed0);
  const std::vector<EpisodeResult> im = run_variant(a, sc, sc.variant("improved"), seed0);
  const EpisodeRunsSummary st = summarize_runs(tr), si = summarize_runs(im);
  if (a.json) {
    auto arr = [&](const std::vector<EpisodeResult>& v) {
      nlohmann::json x = nlohmann::json::array();
      for (const EpisodeResult& r : v) x.push_back(result_json(sc, r));
      return x;
    };
    nlohmann::json j{{"scenario", sc.name}, {"scenario_file", sc.source}, {"seed", seed0}, {"runs", a.runs}};
    if (a.runs == 1) {
      j["traditional"] = result_json(sc, tr.front());
      j["improved"] = result_json(sc, im.front());
    } else {
      j["traditional"] = arr(tr);
      j["improved"] = arr(im);
    }
    std::cout << j.dump() << "\n";
    return kExitOk;
  }
  Table t({"Algorithm", "Path length (m)", "Time (s)", "outcome", "collisions", "min clearance (m)", "replans",
           "cycle mean (ms)", "cycle max (ms)"});
  auto row = [&](const char* name, const std::vector<EpisodeResult>& v, const EpisodeRunsSummary& s) {
    if (a.runs == 1) {
      const EpisodeResult& r = v.front();
      t.row({name, fmt(r.travel_length_m, 2), fmt(r.travel_time_s, 2), std::string(to_string(r.outcome)),
             std::to_string(r.collisions), fmt(r.min_clearance_m), std::to_string(r.replans),
             fmt(1e3 * r.cycle_time_mean_s, 3), fmt(1e3 * r.cycle_time_max_s, 3)});
    } else {
      t.row({name, fmt(s.mean_length_m(), 2), fmt(s.mean_time_s(), 2),
             std::to_string(s.successes) + "/" + std::to_string(s.runs) + " goal", std::to_string(s.collisions),
             fmt(s.min_clearance_m), std::to_string(s.replans), fmt(1e3 * s.mean_cycle_time_s(), 3),
             fmt(1e3 * s.cycle_time_max_s, 3)});
    }
  };
  row("Traditional A*&DWA", tr, st);
  row("Improved A*&DWA", im, si);
  if (!a.markdown)
    std::cout << "scenario: " << sc.name << " (" << sc.source << "), seed " << seed0
              << (a.runs > 1 ? " .. " + std::to_string(seed0 + static_cast<std::uint64_t>(a.runs) - 1) +
                                   " (length and time: means over the runs that reached the goal)"
                             : std::string())
              << "\n";
  std::cout << (a.markdown ? t.markdown() : t.str());
  return kExitOk;
}

}  // namespace

Action add_simulate_command(CLI::App& app) {
  auto a = std::make_shared<SimulateArgs>();
  CLI::App* sub = app.add_subcommand("simulate", "Run the fused planner in closed loop on a scenario (docs/simulation.md)");
  sub->add_option("scenario", a->scenario, "Scenario YAML file (docs/scenarios.md)")->required();
  sub->add_option("--preset", a->preset,
                  "traditional | improved | a variant of the scenario's own (docs/scenarios.md, variants; "
                  "default: the scenario's preset)");
  sub->add_option("--seed", a->seed, "Seed of the moving obstacles (default: the scenario's)");
  sub->add_option("--runs", a->runs, "Run this many seeds, seed .. seed+N-1")->capture_default_str();
  sub->add_option("--trace", a->trace, "Write the episode's trace (JSON, docs/simulation.md) to FILE; with "
                                       "--compare, FILE.traditional.json and FILE.improved.json");
  sub->add_option("--viewer", a->viewer, "Write a self-contained HTML replay of the episode (docs/viewer.md)");
  sub->add_option("--figure", a->figure, "Draw the episode (global path dashed, driven path solid; PNG or SVG)");
  sub->add_option("--trace-candidates", a->trace_candidates, "DWA candidates kept per trace step")
      ->capture_default_str();
  sub->add_option("--set", a->settings,
                  "NAME=VALUE: a scenario key set on top of the file, as the file spells it (docs/scenarios.md), "
                  "e.g. --set overrides.common.dwa.weights.alpha=0.1; repeatable");
  sub->add_option("--realism", a->realism,
                  "ideal | realistic | harsh: the robot's perception and imperfections (docs/simulation.md, "
                  "Realism); the same as --set realism.level=LEVEL, before the --set settings")
      ->check(CLI::IsMember({"ideal", "realistic", "harsh"}));
  sub->add_option("--shared-data", a->shared_data,
                  "Folder replacing ${CHARGENAV_SHARED_DATA} in scenario paths (default: the environment "
                  "variable, else data/third_party in the nearest folder above the scenario that has one)");
  sub->add_flag("--compare", a->compare, "Run both presets and print a table like the paper's Table 5");
  sub->add_flag("--json", a->json, "Print one JSON object instead of the table");
  sub->add_flag("--markdown", a->markdown, "--compare: print the table as GitHub Markdown");
  return [a] { return run_simulate(*a); };
}

}  // namespace chargenav::cli

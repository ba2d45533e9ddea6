#pragma once
/// JSON of the sim module for the CLI, the tests, the benchmarks and the fuzz targets
/// of this project. NOT installed: the public headers are free of nlohmann json (a
/// library user has episode_trace_json() and episode_result_json_text(), episode.hpp).
/// In-tree targets reach it as "sim/sim_json.hpp" through chargenav::internal.
#include <string>

#include <nlohmann/json.hpp>

#include "chargenav/sim/episode.hpp"
#include "chargenav/sim/scenario.hpp"

namespace chargenav {

/// The scenario as JSON, the `scenario` block of its traces (map and variants excluded:
/// a trace's `map` and `options` hold the map and the one variant run).
nlohmann::json scenario_json(const Scenario& sc);
/// The options of a preset as JSON (for traces and --json output): the declared names
/// of fusion_option_set() (option_json.hpp), the scenario files' spelling.
nlohmann::json fusion_options_json(const FusionOptions& o);
/// The keys of `simulate --json`.
nlohmann::json episode_result_json(const EpisodeResult& r);
/// The whole trace (schema: docs/simulation.md, "Trace schema"), numbers rounded to
/// trace.options.decimals.
nlohmann::json trace_json(const EpisodeTrace& trace);

/// run_episode() with the trace written as JSON at the edge: an EpisodeTrace recorded,
/// then trace_json() into `*trace` (nothing recorded when `trace` is null).
EpisodeResult run_episode(const Scenario& sc, const FusionOptions& opt, std::uint64_t seed, nlohmann::json* trace,
                          const TraceOptions& trace_opt = {});

/// Writes `j` to `path` atomically (a temporary file beside it, then rename); throws
/// ParseError(path, 0, reason) on failure, leaving no partial file behind.
void write_json_atomic(const std::string& path, const nlohmann::json& j);

}  // namespace chargenav

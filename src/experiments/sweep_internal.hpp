#pragma once
/// Internals shared by the sweep's sources (sweep.cpp: one task; sweep_run.cpp: the
/// task list and its execution; sweep_shard.cpp / sweep_merge.cpp: shards). Not
/// installed, not part of the public API.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "chargenav/experiments/sweep.hpp"
#include "chargenav/experiments/sweep_shard.hpp"
#include "chargenav/search/workspace.hpp"

namespace chargenav::detail {

/// The rows of map `index` of cell (size, density): every planner on the same map,
/// pair and fields; nullopt when no far-apart connected pair was found in
/// cfg.max_map_attempts draws (the map is skipped).
std::optional<std::vector<SweepMapRow>> run_sweep_map(const SweepConfig& cfg, int size, double density, int index,
                                                      SearchWorkspace& ws);
/// Episode `index` of `sc` with `preset` at `seed`.
SweepEpisodeRow run_sweep_episode(const Scenario& sc, Preset preset, int index, std::uint64_t seed);

/// "map 50x50 d=0.20 #7" or "paper_moving improved #3": progress lines and messages.
std::string sweep_task_text(const SweepConfig& cfg, const SweepTask& t);

/// "%g" of v, for messages.
std::string sweep_num(double v);
/// "%.2f" of a density, for messages.
std::string sweep_density_text(double d);
/// FNV-1a (64 bit) of `s`, continuing from `h`.
std::uint64_t fnv1a(std::string_view s, std::uint64_t h = 0xcbf29ce484222325ULL) noexcept;

}  // namespace chargenav::detail

/// The sweep's task list, its parallel execution and the assembly of the result
/// (include/chargenav/experiments/sweep_shard.hpp; run_sweep() of sweep.hpp).
#include <time.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "chargenav/core/error.hpp"
#include "chargenav/experiments/sweep.hpp"
#include "chargenav/experiments/sweep_shard.hpp"
#include "sweep_internal.hpp"

namespace chargenav {

namespace detail {

std::string sweep_task_text(const SweepConfig& cfg, const SweepTask& t) {
  if (t.kind == SweepTaskKind::episode) {
    return cfg.scenarios[t.scenario].name + " " + std::string(to_string(t.preset)) + " #" + std::to_string(t.episode);
  }
  return "map " + std::to_string(t.size) + "x" + std::to_string(t.size) + " d=" + sweep_density_text(t.density) +
         " #" + std::to_string(t.map_index);
}

namespace {

double thread_cpu_seconds() noexcept {
  timespec ts{};
  if (::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts) != 0) return 0.0;
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace
}  // namespace detail

std::vector<SweepTask> sweep_tasks(const SweepConfig& cfg) {
  std::vector<SweepTask> tasks;
  if (cfg.maps_per_cell > 0) {
    for (std::size_t si = 0; si < cfg.sizes.size(); ++si) {
      for (std::size_t di = 0; di < cfg.densities.size(); ++di) {
        for (int i = 0; i < cfg.maps_per_cell; ++i) {
          SweepTask t;
          t.kind = SweepTaskKind::map;
          t.size = cfg.sizes[si];
          t.density = cfg.densities[di];
          t.map_index = i;
          t.cell = si * cfg.densities.size() + di;
          tasks.push_back(t);
        }
      }
    }
  }
  if (cfg.episodes_per_scenario > 0) {
    for (std::size_t s = 0; s < cfg.scenarios.size(); ++s) {
      for (int j = 0; j < cfg.episodes_per_scenario; ++j) {
        for (Preset p : cfg.presets) {
          SweepTask t;
          t.kind = SweepTaskKind::episode;
          t.scenario = s;
          t.episode = j;
          t.preset = p;
          tasks.push_back(t);
        }
      }
    }
  }
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    tasks[k].id = k;
    tasks[k].cost = sweep_task_cost(cfg, tasks[k]);
  }
  return tasks;
}

double sweep_task_cost(const SweepConfig& cfg, const SweepTask& t) {
  if (t.kind == SweepTaskKind::episode) return 0.3;
  // NB: per-task CPU times of the moderate sweep grow about as size^1.3 (the search
  // explores a band between start and goal, not the whole map).
  double per = 1.5e-5;  // the map, its fields and the reference search
  for (const auto& p : cfg.planners) per += p.smooth ? 3.0e-5 : 2.0e-6;
  return per * std::pow(static_cast<double>(t.size), 1.3);
}

SweepTaskRun run_sweep_tasks(const SweepConfig& cfg, const std::vector<std::size_t>& ids) {
  cfg.validate();
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<SweepTask> tasks = sweep_tasks(cfg);
  std::vector<char> seen(tasks.size(), 0);
  for (std::size_t id : ids) {
    if (id >= tasks.size()) {
      throw InvalidInput("sweep: task " + std::to_string(id) + " does not exist (the sweep has " +
                         std::to_string(tasks.size()) + " tasks)");
    }
    if (seen[id]++) throw InvalidInput("sweep: task " + std::to_string(id) + " is listed twice");
  }
  SweepTaskRun run;
  run.results.resize(ids.size());
  // NB: the execution order (the costliest first) only balances the load; every
  // result lands in its own pre-sized slot whatever the order.
  std::vector<std::size_t> order(ids.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return tasks[ids[a]].cost > tasks[ids[b]].cost; });

  const std::size_t total = order.size();
  int threads = cfg.threads > 0 ? cfg.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(threads), std::max<std::size_t>(total, 1)));
  run.threads_used = threads;

  // Workers pull the next task until the list is done or a task failed.
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex mu;  // guards first_error, done and the progress callback
  std::exception_ptr first_error;
  std::size_t done = 0;
  auto worker = [&] {
    SearchWorkspace ws;
    while (!stop.load(std::memory_order_relaxed)) {
      const std::size_t k = next.fetch_add(1);
      if (k >= total) break;
      const std::size_t slot = order[k];
      const SweepTask& t = tasks[ids[slot]];
      SweepTaskResult& out = run.results[slot];
      try {
        const double c0 = detail::thread_cpu_seconds();
        out.task = t.id;
        if (t.kind == SweepTaskKind::episode) {
          const Scenario& sc = cfg.scenarios[t.scenario];
          const std::uint64_t seed = sweep_episode_seed(cfg.seed, sc.name, t.episode);
          out.episode = detail::run_sweep_episode(sc, t.preset, t.episode, seed);
        } else {
          auto rows = detail::run_sweep_map(cfg, t.size, t.density, t.map_index, ws);
          out.skipped = !rows;
          if (rows) out.maps = std::move(*rows);
        }
        out.cpu_time_s = detail::thread_cpu_seconds() - c0;
        std::lock_guard<std::mutex> lock(mu);
        ++done;
        if (cfg.progress && !stop.load()) {
          SweepProgress pr;
          pr.done = done;
          pr.total = total;
          pr.item = detail::sweep_task_text(cfg, t) + (out.skipped ? " (skipped)" : "");
          pr.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          cfg.progress(pr);
        }
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!first_error) first_error = std::current_exception();
        stop = true;
      }
    }
  };
  if (threads <= 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    pool.reserve(static_cast<std::size_t>(threads));
    for (int i = 0; i < threads; ++i) pool.emplace_back(worker);
    for (auto& th : pool) th.join();
  }
  if (first_error) std::rethrow_exception(first_error);
  run.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return run;
}

SweepResult assemble_sweep(const SweepConfig& cfg, std::vector<SweepTaskResult> results, int threads_used,
                           double wall_time_s) {
  const std::vector<SweepTask> tasks = sweep_tasks(cfg);
  SweepResult res;
  res.config = cfg;
  res.config.progress = nullptr;  // NB: the callback may capture the caller's locals; not kept
  res.threads_used = threads_used;
  res.wall_time_s = wall_time_s;

  // 1. Each result into its task's slot, checked against the task.
  std::vector<SweepTaskResult*> slot(tasks.size(), nullptr);
  for (SweepTaskResult& r : results) {
    if (r.task >= tasks.size()) {
      throw InvalidInput("sweep: result of task " + std::to_string(r.task) + ", but the sweep has only " +
                         std::to_string(tasks.size()) + " tasks");
    }
    const SweepTask& t = tasks[r.task];
    const std::string what = "sweep: task " + std::to_string(t.id) + " (" + detail::sweep_task_text(cfg, t) + ")";
    if (slot[r.task] != nullptr) throw InvalidInput(what + " is present twice");
    bool ok = true;
    if (t.kind == SweepTaskKind::episode) {
      ok = r.episode && r.maps.empty() && !r.skipped && r.episode->scenario == cfg.scenarios[t.scenario].name &&
           r.episode->preset == t.preset && r.episode->episode == t.episode;
    } else {
      ok = !r.episode && (r.skipped ? r.maps.empty() : r.maps.size() == cfg.planners.size());
      for (std::size_t k = 0; ok && k < r.maps.size(); ++k) {
        const SweepMapRow& m = r.maps[k];
        ok = m.size == t.size && m.density == t.density && m.map_index == t.map_index &&
             m.planner == cfg.planners[k].name;
      }
    }
    if (!ok) throw InvalidInput(what + ": its rows do not match the task (another sweep's rows?)");
    slot[r.task] = &r;
  }
  for (const SweepTask& t : tasks) {
    if (slot[t.id] == nullptr) {
      throw InvalidInput("sweep: task " + std::to_string(t.id) + " (" + detail::sweep_task_text(cfg, t) +
                         ") is missing");
    }
  }

  // 2. Gather in task order (the canonical row order) and aggregate.
  const std::size_t cells = cfg.maps_per_cell > 0 ? cfg.sizes.size() * cfg.densities.size() : 0;
  std::vector<std::size_t> skipped(cells, 0);
  for (const SweepTask& t : tasks) {
    SweepTaskResult& r = *slot[t.id];
    if (t.kind == SweepTaskKind::episode) {
      res.episodes.push_back(std::move(*r.episode));
      continue;
    }
    if (r.skipped) ++skipped[t.cell];
    for (auto& m : r.maps) res.maps.push_back(std::move(m));
  }
  for (std::size_t c = 0; c < cells; ++c) {
    if (skipped[c] == 0) continue;
    const int size = cfg.sizes[c / cfg.densities.size()];
    const double d = cfg.densities[c % cfg.densities.size()];
    res.warnings.push_back(std::to_string(skipped[c]) + " of " + std::to_string(cfg.maps_per_cell) + " maps of " +
                           std::to_string(size) + "x" + std::to_string(size) + " at density " +
                           detail::sweep_density_text(d) + " were skipped: no connected start/goal pair at least " +
                           detail::sweep_num(cfg.min_pair_share) + " of the map apart in " +
                           std::to_string(cfg.max_map_attempts) + " draws");
  }
  std::vector<std::string> names;
  for (const auto& p : cfg.planners) names.push_back(p.name);
  if (cfg.maps_per_cell > 0) {
    res.summary = summarize_sweep_maps(res.maps, cfg.sizes, cfg.densities, names, skipped, cfg.confidence);
    std::vector<std::pair<std::string, std::string>> comps;
    for (const auto& c : cfg.comparisons) {
      const bool known = std::find(names.begin(), names.end(), c.first) != names.end() &&
                         std::find(names.begin(), names.end(), c.second) != names.end();
      if (known) {
        comps.push_back(c);
      } else {
        res.warnings.push_back("comparison " + c.first + " vs " + c.second +
                               " skipped: not every planner of it is in the sweep");
      }
    }
    res.paired = pair_sweep_maps(res.maps, cfg.sizes, cfg.densities, comps, cfg.confidence);
  }
  res.episode_summary = summarize_sweep_episodes(res.episodes, cfg.confidence);
  return res;
}

SweepResult run_sweep(const SweepConfig& cfg) {
  std::vector<std::size_t> all(sweep_tasks(cfg).size());
  for (std::size_t k = 0; k < all.size(); ++k) all[k] = k;
  SweepTaskRun run = run_sweep_tasks(cfg, all);
  return assemble_sweep(cfg, std::move(run.results), run.threads_used, run.wall_time_s);
}

}  // namespace chargenav

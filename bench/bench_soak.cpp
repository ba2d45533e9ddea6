/// Soak benchmark (not in CI; docs/reliability.md, "Soak"): many seeds of closed-loop
/// episodes, counting active and passive collisions (docs/simulation.md, "Collisions:
/// active and passive"), with 95 % Wilson intervals.
///
///   bench_soak [--seeds N] [--first S] [--threads T] [--preset improved|traditional]
///              [--markdown] SCENARIO.yaml...
///
/// Defaults: 1000 seeds from 1, 2 threads, the improved preset, relative scenario paths
/// from the source tree's data/scenarios. Episodes are independent (run_episode shares
/// nothing), so they are spread over the threads; the figures do not depend on T.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "chargenav/experiments/stats.hpp"
#include "chargenav/sim/episode.hpp"
#include "chargenav/sim/scenario.hpp"

namespace {

using namespace chargenav;

std::string ci(const ProportionCi& c) {
  char b[96];
  std::snprintf(b, sizeof b, "%zu/%zu (%.1f %%, 95 %% CI %.1f-%.1f %%)", c.successes, c.n, 100.0 * c.p, 100.0 * c.lo,
                100.0 * c.hi);
  return b;
}

int usage() {
  std::cerr << "usage: bench_soak [--seeds N] [--first S] [--threads T] [--preset improved|traditional] "
               "[--markdown] SCENARIO.yaml...\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  int seeds = 1000, threads = 2;
  std::uint64_t first = 1;
  Preset preset = Preset::improved;
  bool markdown = false;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::runtime_error(a + ": missing value");
      return argv[++i];
    };
    try {
      if (a == "--seeds") seeds = std::stoi(value());
      else if (a == "--first") first = std::stoull(value());
      else if (a == "--threads") threads = std::stoi(value());
      else if (a == "--preset") preset = parse_preset(value());
      else if (a == "--markdown") markdown = true;
      else if (a.rfind("--", 0) == 0) return usage();
      else files.push_back(a);
    } catch (const std::exception& e) {
      std::cerr << "bench_soak: " << e.what() << "\n";
      return usage();
    }
  }
  if (files.empty() || seeds < 1 || threads < 1) return usage();

  if (markdown)
    std::cout << "| scenario | preset | episodes | success | episodes with an active collision | active | passive "
                 "| episodes with a passive collision | wall (s) |\n|---|---|---:|---|---|---:|---:|---|---:|\n";
  for (std::string f : files) {
    if (!std::filesystem::exists(f)) f = std::string(CHARGENAV_SOURCE_DIR) + "/data/scenarios/" + f;
    ScenarioLoadOptions lo;
    if (const char* d = std::getenv("CHARGENAV_SHARED_DATA")) lo.shared_data_dir = d;
    else lo.shared_data_dir = CHARGENAV_SHARED_DATA;
    const Scenario sc = load_scenario(f, lo);
    std::vector<EpisodeResult> rs(static_cast<std::size_t>(seeds));
    std::atomic<int> next{0};
    std::exception_ptr error;
    std::atomic<bool> failed{false};
    const auto t0 = std::chrono::steady_clock::now();
    auto work = [&] {
      for (int i; !failed && (i = next++) < seeds;) {
        try {
          rs[static_cast<std::size_t>(i)] = run_episode(sc, sc.options(preset), first + static_cast<std::uint64_t>(i));
        } catch (...) {
          if (!failed.exchange(true)) error = std::current_exception();
        }
      }
    };
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back(work);
    for (std::thread& t : pool) t.join();
    if (error) std::rethrow_exception(error);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    std::size_t ok = 0, with_active = 0, with_passive = 0;
    long active = 0, passive = 0;
    std::string hit;
    for (const EpisodeResult& r : rs) {
      ok += r.success ? 1 : 0;
      with_active += r.collisions_active > 0 ? 1 : 0;
      with_passive += r.collisions_passive > 0 ? 1 : 0;
      active += r.collisions_active;
      passive += r.collisions_passive;
      if (r.collisions > 0)
        hit += " " + std::to_string(r.seed) + (r.collisions_active > 0 ? "a" : "p");
      else if (!r.success)
        hit += " " + std::to_string(r.seed) + ":" + std::string(to_string(r.outcome));
    }
    const auto n = static_cast<std::size_t>(seeds);
    if (markdown) {
      std::cout << "| " << sc.name << " | " << to_string(preset) << " | " << n << " | " << ci(wilson_ci(ok, n))
                << " | " << ci(wilson_ci(with_active, n)) << " | " << active << " | " << passive << " | "
                << ci(wilson_ci(with_passive, n)) << " | " << static_cast<int>(wall + 0.5) << " |\n";
      std::cerr << sc.name << ": seeds with a collision (a = active, p = passive) or another failure:"
                << (hit.empty() ? " none" : hit) << "\n";
    } else {
      std::cout << sc.name << " (" << to_string(preset) << ", seeds " << first << ".." << first + n - 1 << ", "
                << threads << " threads, " << wall << " s)\n"
                << "  success                   " << ci(wilson_ci(ok, n)) << "\n"
                << "  with an active collision  " << ci(wilson_ci(with_active, n)) << "; active collisions " << active
                << "\n"
                << "  with a passive collision  " << ci(wilson_ci(with_passive, n)) << "; passive collisions "
                << passive << "\n"
                << "  seeds with a collision (a = active, p = passive) or another failure:" << (hit.empty() ? " none" : hit)
                << "\n";
    }
  }
  return 0;
}

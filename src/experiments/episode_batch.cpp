/// Seeded batches of fused-planner episodes (include/chargenav/experiments/episode_batch.hpp).
#include "chargenav/experiments/episode_batch.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>

#include <limits>

#include "chargenav/core/error.hpp"
#include "chargenav/core/options.hpp"

namespace chargenav {

std::vector<EpisodeVariant> dwa_ablation_variants(const Scenario& sc) {
  std::vector<EpisodeVariant> v;
  v.push_back({"traditional", sc.options(Preset::traditional)});
  const FusionOptions& imp = sc.options(Preset::improved);
  v.push_back({"improved", imp});
  EpisodeVariant a{"no dynamic heading", imp};
  a.options.dwa.dynamic_heading.enabled = false;
  v.push_back(a);
  EpisodeVariant b{"no guidance", imp};
  b.options.dwa.guidance.enabled = false;
  v.push_back(b);
  EpisodeVariant c{"no prediction", imp};
  c.options.dwa.predict_moving = false;
  v.push_back(c);
  return v;
}

void parallel_for_index(std::size_t total, int threads, const std::function<void(std::size_t)>& job) {
  if (threads < 0) option_error("threads", "an integer >= 0 (0 = one per core)", std::to_string(threads));
  if (total == 0) return;
  const int workers = std::max(
      1, std::min<int>(threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency())),
                       static_cast<int>(std::min<std::size_t>(total, std::numeric_limits<int>::max()))));
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&] {
    for (std::size_t i = next++; i < total; i = next++) {
      try {
        job(i);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next = total;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

std::vector<BatchEpisode> run_episode_batch(const Scenario& sc, const std::vector<EpisodeVariant>& variants,
                                            std::uint64_t first_seed, int seeds, int threads) {
  require_count(seeds, 1, std::numeric_limits<int>::max(), "episode_batch.seeds");
  if (threads < 0) option_error("episode_batch.threads", "an integer >= 0 (0 = one per core)", std::to_string(threads));
  for (const EpisodeVariant& v : variants) v.options.validate();
  const std::size_t total = variants.size() * static_cast<std::size_t>(seeds);
  std::vector<BatchEpisode> rows(total);
  parallel_for_index(total, threads, [&](std::size_t i) {
    const std::size_t vi = i / static_cast<std::size_t>(seeds);
    const std::uint64_t seed = first_seed + i % static_cast<std::size_t>(seeds);
    rows[i] = {variants[vi].name, seed, run_episode(sc, variants[vi].options, seed)};
  });
  return rows;
}

std::vector<BatchSummary> summarize_batch(const std::vector<BatchEpisode>& rows, double level) {
  std::vector<BatchSummary> out;
  std::vector<std::string> order;
  for (const BatchEpisode& r : rows)
    if (std::find(order.begin(), order.end(), r.variant) == order.end()) order.push_back(r.variant);
  for (const std::string& name : order) {
    BatchSummary s;
    s.variant = name;
    std::size_t ok = 0, hit = 0, hit_active = 0, at_moving = 0;
    std::vector<double> len, time, clr, st, mv;
    for (const BatchEpisode& r : rows) {
      if (r.variant != name) continue;
      const EpisodeResult& e = r.result;
      ++s.n;
      ok += e.success ? 1 : 0;
      hit += e.collisions > 0 ? 1 : 0;
      hit_active += e.collisions_active > 0 ? 1 : 0;
      at_moving += e.min_moving_clearance_m < e.min_static_clearance_m ? 1 : 0;
      if (e.success) {
        len.push_back(e.travel_length_m);
        time.push_back(e.travel_time_s);
      }
      clr.push_back(e.min_clearance_m);
      st.push_back(e.min_static_clearance_m);
      mv.push_back(e.min_moving_clearance_m);
    }
    s.success = wilson_ci(ok, s.n, level);
    s.collided = wilson_ci(hit, s.n, level);
    s.collided_active = wilson_ci(hit_active, s.n, level);
    s.min_at_moving = wilson_ci(at_moving, s.n, level);
    s.travel_length_m = mean_ci(len, level);
    s.travel_time_s = mean_ci(time, level);
    s.min_clearance_m = mean_ci(clr, level);
    s.min_static_clearance_m = mean_ci(st, level);
    s.min_moving_clearance_m = mean_ci(mv, level);
    s.min_clearances = std::move(clr);
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace chargenav

/// The robustness study (include/chargenav/experiments/robustness.hpp).
#include "chargenav/experiments/robustness.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <set>

#include "chargenav/core/error.hpp"
#include "chargenav/core/options.hpp"

namespace chargenav {

namespace {

/// One imperfection of the realistic level: its name and how to copy its fields.
struct Imperfection {
  const char* name;
  std::function<void(RealismOptions& to, const RealismOptions& from)> copy;
};

const std::vector<Imperfection>& imperfections() {
  static const std::vector<Imperfection> list = {
      {"pose noise",
       [](RealismOptions& o, const RealismOptions& r) {
         o.pose_noise_m = r.pose_noise_m;
         o.pose_noise_rad = r.pose_noise_rad;
       }},
      {"drift",
       [](RealismOptions& o, const RealismOptions& r) {
         o.drift_m_per_m = r.drift_m_per_m;
         o.drift_rad_per_m = r.drift_rad_per_m;
       }},
      {"latency", [](RealismOptions& o, const RealismOptions& r) { o.latency_cycles = r.latency_cycles; }},
      {"slip",
       [](RealismOptions& o, const RealismOptions& r) {
         o.slip_scale_vx = r.slip_scale_vx;
         o.slip_scale_vy = r.slip_scale_vy;
         o.slip_scale_wz = r.slip_scale_wz;
         o.slip_noise_mps = r.slip_noise_mps;
         o.slip_noise_radps = r.slip_noise_radps;
       }},
      {"lidar",
       [](RealismOptions& o, const RealismOptions& r) {
         o.perception = r.perception;
         o.lidar = r.lidar;
       }},
      {"social pedestrians",
       [](RealismOptions& o, const RealismOptions& r) { o.social_pedestrians = r.social_pedestrians; }},
  };
  return list;
}

void require_unique(const std::vector<std::string>& names, const char* what) {
  std::set<std::string> seen;
  for (const std::string& n : names) {
    if (n.empty()) throw InvalidInput(std::string("robustness study: a ") + what + " has no name");
    if (!seen.insert(n).second) throw InvalidInput(std::string("robustness study: duplicate ") + what + " '" + n + "'");
  }
}

std::size_t index_of(const std::vector<std::string>& v, const std::string& x) {
  return static_cast<std::size_t>(std::find(v.begin(), v.end(), x) - v.begin());
}

}  // namespace

std::vector<std::string> realism_field_differences(const RealismOptions& a, const RealismOptions& b) {
  std::vector<std::string> d;
  auto cmp = [&](bool differs, const char* name) {
    if (differs) d.emplace_back(name);
  };
  cmp(a.perception != b.perception, "perception");
  cmp(a.pose_noise_m != b.pose_noise_m, "pose_noise_m");
  cmp(a.pose_noise_rad != b.pose_noise_rad, "pose_noise_deg");
  cmp(a.drift_m_per_m != b.drift_m_per_m, "drift_m_per_m");
  cmp(a.drift_rad_per_m != b.drift_rad_per_m, "drift_deg_per_m");
  cmp(a.latency_cycles != b.latency_cycles, "latency_cycles");
  cmp(a.slip_scale_vx != b.slip_scale_vx, "slip.scale_vx");
  cmp(a.slip_scale_vy != b.slip_scale_vy, "slip.scale_vy");
  cmp(a.slip_scale_wz != b.slip_scale_wz, "slip.scale_wz");
  cmp(a.slip_noise_mps != b.slip_noise_mps, "slip.noise_mps");
  cmp(a.slip_noise_radps != b.slip_noise_radps, "slip.noise_radps");
  cmp(a.social_pedestrians != b.social_pedestrians, "social_pedestrians");
  cmp(a.recovery != b.recovery, "recovery");
  cmp(a.compensate_latency != b.compensate_latency, "compensate_latency");
  cmp(a.lidar.beams != b.lidar.beams, "lidar.beams");
  cmp(a.lidar.fov_rad != b.lidar.fov_rad, "lidar.fov_deg");
  cmp(a.lidar.range_min_m != b.lidar.range_min_m, "lidar.range_min_m");
  cmp(a.lidar.range_max_m != b.lidar.range_max_m, "lidar.range_max_m");
  cmp(a.lidar.rate_hz != b.lidar.rate_hz, "lidar.rate_hz");
  cmp(a.lidar.range_noise_m != b.lidar.range_noise_m, "lidar.range_noise_m");
  cmp(a.lidar.dropout != b.lidar.dropout, "lidar.dropout");
  return d;
}

std::vector<RobustnessCondition> robustness_conditions() {
  const RealismOptions ideal = realism_level(RealismLevel::ideal);
  const RealismOptions realistic = realism_level(RealismLevel::realistic);
  const RealismOptions harsh = realism_level(RealismLevel::harsh);
  std::vector<RobustnessCondition> out;
  out.push_back({"ideal", 0.0, {}, ideal});
  for (const Imperfection& imp : imperfections()) {
    RobustnessCondition c{imp.name, std::numeric_limits<double>::quiet_NaN(), {}, ideal};
    imp.copy(c.realism, realistic);
    c.fields = realism_field_differences(ideal, c.realism);
    out.push_back(std::move(c));
  }
  out.push_back({"realistic", 1.0, realism_field_differences(ideal, realistic), realistic});
  out.push_back({"harsh", 2.0, realism_field_differences(ideal, harsh), harsh});
  return out;
}

void RobustnessOptions::validate() const {
  require_count(seeds, 1, std::numeric_limits<int>::max(), "robustness.seeds");
  if (threads < 0) option_error("robustness.threads", "an integer >= 0 (0 = one per core)", std::to_string(threads));
  if (!(level > 0.0 && level < 1.0)) option_error("robustness.level", "a number in (0, 1)", std::to_string(level));
}

const RobustnessCell* RobustnessResult::find(const std::string& scenario, const std::string& condition,
                                             Preset preset) const {
  for (const RobustnessCell& c : cells)
    if (c.scenario == scenario && c.condition == condition && c.preset == preset) return &c;
  return nullptr;
}

const EpisodeResult* RobustnessResult::episode(const std::string& scenario, const std::string& condition,
                                               Preset preset, std::uint64_t seed) const {
  const std::size_t si = index_of(scenarios, scenario);
  for (const RobustnessEpisode& e : episodes)
    if (e.scenario == si && conditions[e.condition].name == condition && e.preset == preset && e.seed == seed)
      return &e.result;
  return nullptr;
}

std::vector<BatchEpisode> RobustnessResult::batch_rows(const std::string& scenario,
                                                       const std::string& condition) const {
  const std::size_t si = index_of(scenarios, scenario);
  std::size_t ci = conditions.size();
  for (std::size_t k = 0; k < conditions.size(); ++k)
    if (conditions[k].name == condition) ci = k;
  std::vector<BatchEpisode> rows;
  for (const RobustnessEpisode& e : episodes)
    if (e.scenario == si && e.condition == ci) rows.push_back({std::string(to_string(e.preset)), e.seed, e.result});
  return rows;
}

RobustnessResult run_robustness_study(const std::vector<RobustnessScenario>& scenarios,
                                      const std::vector<RobustnessCondition>& conditions,
                                      const RobustnessOptions& opt) {
  opt.validate();
  if (scenarios.empty()) throw InvalidInput("robustness study: no scenario");
  if (conditions.empty()) throw InvalidInput("robustness study: no condition");
  RobustnessResult r;
  r.options = opt;
  r.conditions = conditions;
  for (const RobustnessScenario& s : scenarios) r.scenarios.push_back(s.name);
  std::vector<std::string> cond_names;
  for (const RobustnessCondition& c : conditions) {
    c.realism.validate();
    cond_names.push_back(c.name);
  }
  require_unique(r.scenarios, "scenario");
  require_unique(cond_names, "condition");
  // Every (scenario, condition) as its own scenario copy: the condition's realism.
  std::vector<Scenario> worlds;
  worlds.reserve(scenarios.size() * conditions.size());
  for (const RobustnessScenario& s : scenarios)
    for (const RobustnessCondition& c : conditions) {
      Scenario w = s.scenario;
      w.episode.realism = c.realism;
      worlds.push_back(std::move(w));
    }
  constexpr Preset kPresets[] = {Preset::traditional, Preset::improved};
  const std::size_t seeds = static_cast<std::size_t>(opt.seeds);
  r.episodes.resize(worlds.size() * 2 * seeds);
  // The lidar episodes (~5x the cost of the others) are handed out first, so that the
  // last jobs are short and the workers finish together. NB: episode i is still
  // stored in slot i: the order changes the wall time only.
  std::vector<std::size_t> order(r.episodes.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_partition(order.begin(), order.end(), [&](std::size_t i) {
    return worlds[i / (2 * seeds)].episode.realism.perception == PerceptionMode::lidar;
  });
  parallel_for_index(order.size(), opt.threads, [&](std::size_t k) {
    const std::size_t i = order[k];
    const std::size_t wi = i / (2 * seeds);
    const Preset preset = kPresets[(i / seeds) % 2];
    const std::uint64_t seed = opt.first_seed + i % seeds;
    const Scenario& w = worlds[wi];
    r.episodes[i] = {wi / conditions.size(), wi % conditions.size(), preset, seed,
                     run_episode(w, w.options(preset), seed)};
  });
  r.cells = summarize_robustness(r.scenarios, r.conditions, r.episodes, opt.level);
  return r;
}

std::vector<RobustnessCell> summarize_robustness(const std::vector<std::string>& scenarios,
                                                 const std::vector<RobustnessCondition>& conditions,
                                                 const std::vector<RobustnessEpisode>& episodes, double level) {
  std::vector<RobustnessCell> out;
  for (std::size_t si = 0; si < scenarios.size(); ++si)
    for (std::size_t ci = 0; ci < conditions.size(); ++ci)
      for (Preset p : {Preset::traditional, Preset::improved}) {
        RobustnessCell c;
        c.scenario = scenarios[si];
        c.condition = conditions[ci].name;
        c.preset = p;
        std::size_t ok = 0;
        std::vector<double> active, time;
        double sq = 0.0;
        for (const RobustnessEpisode& e : episodes) {
          if (e.scenario != si || e.condition != ci || e.preset != p) continue;
          const EpisodeResult& x = e.result;
          ++c.n;
          ok += x.success ? 1 : 0;
          c.collisions_active += x.collisions_active;
          c.collisions_passive += x.collisions_passive;
          active.push_back(x.collisions_active);
          if (x.success) time.push_back(x.travel_time_s);
          c.timeouts += x.outcome == Outcome::timeout ? 1 : 0;
          c.stuck += x.outcome == Outcome::stuck ? 1 : 0;
          c.collision_stops += x.outcome == Outcome::collision ? 1 : 0;
          c.no_path += x.outcome == Outcome::no_path ? 1 : 0;
          if (x.track_velocity_samples > 0) {
            c.track_velocity_samples += x.track_velocity_samples;
            sq += x.track_velocity_rmse_mps * x.track_velocity_rmse_mps * x.track_velocity_samples;
          }
        }
        if (c.n == 0) continue;
        c.success = wilson_ci(ok, c.n, level);
        c.active_per_episode = mean_ci(active, level);
        c.travel_time_s = mean_ci(time, level);
        if (c.track_velocity_samples > 0)
          c.track_velocity_rmse_mps = std::sqrt(sq / static_cast<double>(c.track_velocity_samples));
        out.push_back(std::move(c));
      }
  return out;
}

bool rate_above(const ProportionCi& a, const ProportionCi& b) noexcept { return a.n > 0 && b.n > 0 && a.lo > b.hi; }

Chart robustness_chart(const RobustnessResult& r, const std::vector<std::string>& scenarios) {
  for (const std::string& s : scenarios)
    if (index_of(r.scenarios, s) == r.scenarios.size())
      throw InvalidInput("robustness chart: no scenario '" + s + "' in the study");
  std::vector<const RobustnessCondition*> axis;
  for (const RobustnessCondition& c : r.conditions)
    if (std::isfinite(c.noise_level)) axis.push_back(&c);
  std::sort(axis.begin(), axis.end(), [](auto* a, auto* b) { return a->noise_level < b->noise_level; });
  Chart chart;
  chart.title = "Robustness: both presets against the noise level (" + std::to_string(r.options.seeds) +
                " seeds, 95 % intervals)";
  chart.opt.columns = static_cast<int>(std::max<std::size_t>(1, scenarios.size()));
  chart.opt.width_px = 520 * chart.opt.columns + 160;
  chart.opt.height_px = 760;
  chart.opt.dodge_px = 8.0;
  std::vector<double> ticks;
  for (const RobustnessCondition* c : axis) ticks.push_back(c->noise_level);
  const std::pair<Preset, Rgb> presets[] = {{Preset::traditional, colors::yellow}, {Preset::improved, colors::purple}};
  for (int row = 0; row < 2; ++row)
    for (const std::string& s : scenarios) {
      ChartPanel panel;
      panel.title = s;
      panel.x.label = "noise level (ideal 0, realistic 1, harsh 2)";
      panel.x.ticks = ticks;
      panel.x.tick_format = "%g";
      if (!ticks.empty()) {
        panel.x.min = ticks.front() - 0.25;
        panel.x.max = ticks.back() + 0.25;
      }
      panel.y.label = row == 0 ? "success rate" : "active contacts per episode";
      panel.y.include_zero = true;
      if (row == 0) {
        panel.y.min = 0.0;
        panel.y.max = 1.0;
      }
      for (const auto& [p, color] : presets) {
        ChartSeries ser;
        ser.label = std::string(to_string(p));
        ser.color = color;
        ser.marker = p == Preset::traditional ? MarkerShape::square : MarkerShape::circle;
        for (const RobustnessCondition* c : axis) {
          const RobustnessCell* cell = r.find(s, c->name, p);
          if (!cell) continue;
          ser.x.push_back(c->noise_level);
          if (row == 0) {
            ser.y.push_back(cell->success.p);
            ser.y_lo.push_back(cell->success.lo);
            ser.y_hi.push_back(cell->success.hi);
          } else {
            const MeanCi& m = cell->active_per_episode;
            ser.y.push_back(m.mean);
            ser.y_lo.push_back(m.n > 1 ? std::max(0.0, m.lo) : std::numeric_limits<double>::quiet_NaN());
            ser.y_hi.push_back(m.n > 1 ? m.hi : std::numeric_limits<double>::quiet_NaN());
          }
        }
        panel.series.push_back(std::move(ser));
      }
      chart.panels.push_back(std::move(panel));
    }
  return chart;
}

}  // namespace chargenav

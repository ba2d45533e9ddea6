// Recovery behaviours (fusion/recovery.hpp, docs/simulation.md "Recovery"): the sequence on
// a doorway an unknown obstacle makes too narrow, the give-up when no way exists, the
// zero-command trigger on a hand-made stall, the options' validation, and no recovery
// where nothing goes wrong.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "chargenav/core/error.hpp"
#include "chargenav/sim/episode.hpp"
#include "chargenav/fusion/recovery.hpp"
#include "sim/sim_json.hpp"

namespace chargenav {
namespace {

using json = nlohmann::json;

/// A 10 x 6 m room at 0.1 m split by a wall at x = 5 with two 1.2 m doorways: the
/// direct one (y 2.4 .. 3.6) and, unless `closed_detour`, a detour one (y 4.6 .. 5.8).
/// An unknown obstacle fills y 2.4 .. 3.2 of the direct doorway, leaving 0.4 m: too
/// narrow for the 0.5 m robot, wide enough for the planner's 0.15 m inflation (so the
/// blocked re-plan keeps the doorway and only the recovery gets the robot round).
Scenario doorway(bool closed_detour) {
  Scenario sc;
  sc.name = closed_detour ? "doorway_no_way" : "doorway_blocked";
  WorldSpec w;
  w.known = GridMap(100, 60, 0.1);
  for (int y = 0; y < 60; ++y) {
    const bool direct = y >= 24 && y < 36;
    const bool detour = !closed_detour && y >= 46 && y < 58;
    if (!direct && !detour)
      for (int x = 49; x < 51; ++x) w.known.set_blocked(Cell{x, y}, true);
  }
  for (int y = 24; y < 32; ++y)
    for (int x = 49; x < 51; ++x) w.unknown_cells.push_back(Cell{x, y});
  sc.set_world(std::move(w));
  sc.robot = default_mecanum_robot();
  sc.robot.footprint.shape = FootprintShape::circle;
  sc.robot.footprint.radius_m = 0.25;
  sc.task.start = Pose2{1.5, 3.0, 0.0};
  sc.task.goal = Pose2{8.5, 3.0, 0.0};
  sc.episode.time_limit_s = 150.0;
  sc.episode.stuck_time_s = 60.0;
  for (FusionOptions* f : {&sc.options(Preset::traditional), &sc.options(Preset::improved)}) {
    f->inflation.radius_m = 0.15;
    f->recovery.enabled = true;
  }
  return sc;
}

/// The recovery events of a trace, in order.
std::vector<RecoveryEvent> recovery_events(const EpisodeTrace& tr) {
  std::vector<RecoveryEvent> out;
  for (const TraceEvent& e : tr.events)
    if (e.type == TraceEvent::Type::recovery) out.push_back(e.recovery);
  return out;
}

TEST(Recovery, ABlockedDoorwayIsLeftThroughTheActionsInOrderAndTheOtherDoorway) {
  const Scenario sc = doorway(false);
  EpisodeTrace tr;
  const EpisodeResult r = run_episode(sc, sc.options(Preset::improved), 1, &tr);
  EXPECT_EQ(r.outcome, Outcome::goal) << r.message;
  EXPECT_EQ(r.collisions, 0);
  ASSERT_GE(r.recoveries, 1);
  EXPECT_FALSE(r.recovery_gave_up);
  EXPECT_EQ(r.recovery_replan, r.recoveries);
  EXPECT_EQ(r.replans_recovery, r.recovery_replan);
  EXPECT_GE(r.recovery_clear, 1);
  // Through the detour doorway: the driven path passed y >= 5.
  double ymax = 0.0;
  for (const TraceStep& s : tr.steps) ymax = std::max(ymax, s.pose.y);
  EXPECT_GT(ymax, 4.6);

  // The events: per attempt clear, back_up, rotate, replan (skipped ones say ran: false),
  // each replan action followed by the replan event with reason recovery.
  const std::vector<RecoveryEvent> ev = recovery_events(tr);
  ASSERT_EQ(ev.size(), 4u * static_cast<std::size_t>(r.recoveries));
  const RecoveryAction order[] = {RecoveryAction::clear, RecoveryAction::back_up, RecoveryAction::rotate,
                                  RecoveryAction::replan};
  for (std::size_t i = 0; i < ev.size(); ++i) {
    EXPECT_EQ(ev[i].action, order[i % 4]) << i;
    EXPECT_EQ(ev[i].trigger, ev[i - i % 4].trigger) << i;
  }
  for (std::size_t i = 0; i + 1 < tr.events.size(); ++i)
    if (tr.events[i].type == TraceEvent::Type::recovery && tr.events[i].recovery.action == RecoveryAction::replan) {
      EXPECT_EQ(tr.events[i + 1].type, TraceEvent::Type::replan);
      EXPECT_EQ(tr.events[i + 1].reason, PlanReason::recovery);
      EXPECT_TRUE(tr.events[i].recovery.found);
    }
  // Steps driven by an action say so.
  int rec_steps = 0;
  for (const TraceStep& s : tr.steps)
    if (s.mode == ControlMode::recovery) {
      ++rec_steps;
      EXPECT_NE(s.recovery_action, RecoveryAction::none);
    }
  EXPECT_GT(rec_steps, 0);

  // The same in the trace JSON.
  const json j = json::parse(episode_trace_json(tr));
  std::vector<std::string> actions;
  for (const json& e : j["events"])
    if (e["type"] == "recovery") {
      actions.push_back(e["action"].get<std::string>());
      EXPECT_TRUE(e.contains("reason") && e.contains("attempt") && e.contains("ran") && e.contains("pose"));
    }
  ASSERT_GE(actions.size(), 4u);
  EXPECT_EQ(actions[0], "clear");
  EXPECT_EQ(actions[1], "back_up");
  EXPECT_EQ(actions[2], "rotate");
  EXPECT_EQ(actions[3], "replan");
  EXPECT_EQ(j["result"]["recoveries"], r.recoveries);
  EXPECT_EQ(j["result"]["recovery_gave_up"], false);

  // Without recovery the same episode ends stuck in front of the doorway.
  FusionOptions off = sc.options(Preset::improved);
  off.recovery.enabled = false;
  const EpisodeResult r0 = run_episode(sc, off, 1);
  EXPECT_NE(r0.outcome, Outcome::goal) << r0.message;
  EXPECT_EQ(r0.recoveries, 0);
}

TEST(Recovery, GivesUpAfterMaxAttemptsWhenNoWayExists) {
  Scenario sc = doorway(true);
  sc.options(Preset::improved).recovery.max_attempts = 2;
  EpisodeTrace tr;
  const EpisodeResult r = run_episode(sc, sc.options(Preset::improved), 1, &tr);
  EXPECT_EQ(r.outcome, Outcome::stuck);
  EXPECT_TRUE(r.recovery_gave_up);
  EXPECT_EQ(r.recoveries, 2);
  EXPECT_NE(r.message.find("recovery gave up"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("after 2 attempts"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("last action: replan"), std::string::npos) << r.message;
  const std::vector<RecoveryEvent> ev = recovery_events(tr);
  ASSERT_FALSE(ev.empty());
  EXPECT_EQ(ev.back().action, RecoveryAction::give_up);
  EXPECT_EQ(ev.back().attempt, 2);
  EXPECT_EQ(ev.size(), 2u * 4u + 1u);
  const json j = json::parse(episode_trace_json(tr));
  EXPECT_EQ(j["events"].back()["action"], "give_up");
  EXPECT_EQ(j["result"]["recovery_gave_up"], true);
}

TEST(Recovery, TheZeroCommandTriggerFiresOnAHandMadeStall) {
  RecoveryOptions o;
  o.enabled = true;
  o.zero_command_s = 3.0;
  o.no_progress_s = 0.0;  // only the zero-command trigger
  RecoveryMonitor m(o);
  m.reset(0.0);
  RecoveryTrigger why = RecoveryTrigger::no_progress;
  // The DWA says ok and commands (almost) nothing, cycle after cycle.
  const Twist2 stall{0.0004, -0.0002, 0.001};
  ASSERT_TRUE(zero_command(stall, o));
  EXPECT_FALSE(zero_command(Twist2{0.05, 0.0, 0.0}, o));
  int fired_at = -1;
  for (int k = 0; k <= 40 && fired_at < 0; ++k)
    if (m.observe(0.1 * k, false, true, zero_command(stall, o), why)) fired_at = k;
  EXPECT_EQ(fired_at, 30);  // 3 s of 0.1 s cycles
  EXPECT_EQ(why, RecoveryTrigger::zero_command);
  // A real command in between starts the run again; so does a reset.
  m.reset(0.0);
  for (int k = 0; k < 20; ++k) EXPECT_FALSE(m.observe(0.1 * k, false, true, true, why));
  EXPECT_FALSE(m.observe(2.0, false, true, false, why));
  for (int k = 21; k < 50; ++k) EXPECT_FALSE(m.observe(0.1 * k, false, true, true, why)) << k;
  EXPECT_TRUE(m.observe(5.1, false, true, true, why));
  // Braking because nothing is admissible is not the zero-command case.
  RecoveryOptions na = o;
  na.no_admissible_cycles = 0;
  RecoveryMonitor m2(na);
  m2.reset(0.0);
  for (int k = 0; k < 60; ++k) EXPECT_FALSE(m2.observe(0.1 * k, false, false, true, why));
  // No progress: fires after no_progress_s, and progress restarts it.
  RecoveryOptions np;
  np.zero_command_s = 0.0;
  np.no_admissible_cycles = 0;
  np.no_progress_s = 5.0;
  RecoveryMonitor m3(np);
  m3.reset(0.0);
  EXPECT_FALSE(m3.observe(4.0, false, true, false, why));
  EXPECT_FALSE(m3.observe(4.5, true, true, false, why));
  EXPECT_FALSE(m3.observe(9.0, false, true, false, why));
  EXPECT_TRUE(m3.observe(9.5, false, true, false, why));
  EXPECT_EQ(why, RecoveryTrigger::no_progress);
}

TEST(Recovery, OptionsValidationNamesTheField) {
  auto message = [](const FusionOptions& f) {
    try {
      f.validate();
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  FusionOptions f = fusion_preset(Preset::improved);
  EXPECT_EQ(message(f), "");
  EXPECT_FALSE(f.recovery.enabled);  // off in both presets
  EXPECT_FALSE(fusion_preset(Preset::traditional).recovery.enabled);
  f.recovery.no_progress_s = -1.0;
  EXPECT_NE(message(f).find("fusion.recovery.no_progress_s"), std::string::npos) << message(f);
  f = fusion_preset(Preset::improved);
  f.recovery.max_attempts = 0;
  EXPECT_NE(message(f).find("fusion.recovery.max_attempts"), std::string::npos) << message(f);
  f = fusion_preset(Preset::improved);
  f.recovery.back_up_speed_mps = 0.0;
  EXPECT_NE(message(f).find("fusion.recovery.back_up_speed_mps"), std::string::npos) << message(f);
  RecoveryOptions r;
  r.rotate_tolerance_deg = 200.0;
  EXPECT_THROW(r.validate(), InvalidInput);
  // The names of the override block and of `simulate --set`.
  const json j = fusion_options_json(fusion_preset(Preset::improved));
  ASSERT_TRUE(j.contains("fusion")) << j.dump();
  EXPECT_TRUE(j["fusion"].contains("recovery")) << j["fusion"].dump();
  EXPECT_EQ(j["fusion"]["recovery"]["enabled"], false);
  EXPECT_EQ(j["fusion"]["recovery"]["max_attempts"], 3);
}

TEST(Recovery, NothingGoesWrongNoRecoveryAndTheSameEpisode) {
  // The doorway scenario without the unknown obstacle: the robot drives through.
  Scenario sc = doorway(false);
  WorldSpec open_door = *sc.world;
  open_door.unknown_cells.clear();
  sc.set_world(std::move(open_door));
  EpisodeTrace tr;
  const EpisodeResult on = run_episode(sc, sc.options(Preset::improved), 1, &tr);
  EXPECT_EQ(on.outcome, Outcome::goal) << on.message;
  EXPECT_EQ(on.recoveries, 0);
  EXPECT_TRUE(recovery_events(tr).empty());
  for (const TraceStep& s : tr.steps) EXPECT_NE(s.mode, ControlMode::recovery);
  FusionOptions off = sc.options(Preset::improved);
  off.recovery.enabled = false;
  const EpisodeResult r0 = run_episode(sc, off, 1);
  EXPECT_EQ(r0.travel_time_s, on.travel_time_s);
  EXPECT_EQ(r0.travel_length_m, on.travel_length_m);
  EXPECT_EQ(r0.cycles, on.cycles);
}

TEST(Recovery, Names) {
  EXPECT_EQ(to_string(ControlMode::recovery), "recovery");
  EXPECT_EQ(to_string(PlanReason::recovery), "recovery");
  EXPECT_EQ(to_string(RecoveryTrigger::zero_command), "zero_command");
  EXPECT_EQ(to_string(RecoveryAction::back_up), "back_up");
  EXPECT_EQ(to_string(RecoveryAction::give_up), "give_up");
}

}  // namespace
}  // namespace chargenav

// The option facility (core/options.hpp): parsing, checking, the one message format,
// presets applied before overrides, included sets, scaled members and the docs table.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <string>

#include "core/option_member.hpp"
#include "chargenav/core/error.hpp"
#include "chargenav/core/options.hpp"

namespace chargenav {
namespace {

enum class Mode { fast, careful };
std::string_view to_string(Mode m) { return m == Mode::fast ? "fast" : "careful"; }

struct Inner {
  int count = 3;
};
struct Demo {
  double radius_m = 1.0;
  double angle_rad = 0.5;
  bool on = true;
  Mode mode = Mode::fast;
  Inner inner;
  int resets = 0;
};

template <class O>
void visit_inner(OptionVisitor& v, O& o) {
  v.integer(CHARGENAV_MEMBER(o, count), 1, 10, "how many");
}

const OptionSet<Inner>& inner_set() {
  static const OptionSet<Inner> s(Inner{}, visit_inner<Inner>, visit_inner<const Inner>);
  return s;
}

template <class O>
void visit_demo(OptionVisitor& v, O& o) {
  v.choice(CHARGENAV_MEMBER(o, mode), choice_names({Mode::fast, Mode::careful}), "the mode", {.selects = true});
  v.real(CHARGENAV_MEMBER(o, radius_m), OptionBounds::positive(), "a radius");
  v.real(CHARGENAV_MEMBER(o, angle_rad), OptionBounds::open_closed(0.0, 180.0), "an angle",
         {.what = "an angle in (0, 180] deg", .scale_num = 180.0, .scale_den = std::numbers::pi, .name = "angle_deg"});
  v.flag(CHARGENAV_MEMBER(o, on), "a switch");
  v.include(inner_set(), CHARGENAV_MEMBER(o, inner));
}

void demo_preset(Demo& o, const std::vector<OptionAssignment>& sel) {
  const int r = o.resets + 1;
  o = Demo{};
  o.resets = r;
  for (const auto& [n, v] : sel)
    if (n == "mode" && std::get<std::string>(v) == "careful") o.mode = Mode::careful, o.radius_m = 2.0;
}

const OptionSet<Demo>& demo_set() {
  static const OptionSet<Demo> s(Demo{}, visit_demo<Demo>, visit_demo<const Demo>, demo_preset);
  return s;
}

/// A set that includes Demo under a prefix: Demo's preset applies to its part.
struct Outer {
  Demo part;
  double gain = 1.0;
};

template <class O>
void visit_outer(OptionVisitor& v, O& o) {
  v.real(CHARGENAV_MEMBER(o, gain), OptionBounds::non_negative(), "a gain");
  v.include(demo_set(), CHARGENAV_MEMBER(o, part));
}

const OptionSet<Outer>& outer_set() {
  static const OptionSet<Outer> s(Outer{}, visit_outer<Outer>, visit_outer<const Outer>);
  return s;
}

std::string message(const std::function<void()>& f) {
  try {
    f();
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "no error";
}

TEST(Options, ParsesTextByKind) {
  const OptionSet<Demo>& s = demo_set();
  EXPECT_EQ(std::get<double>(s.find("radius_m")->parse("0.25", "r")), 0.25);
  EXPECT_EQ(std::get<double>(s.find("radius_m")->parse("1e-3", "r")), 1e-3);
  EXPECT_EQ(std::get<bool>(s.find("on")->parse("no", "on")), false);
  EXPECT_EQ(std::get<bool>(s.find("on")->parse("True", "on")), true);
  EXPECT_EQ(std::get<long long>(s.find("inner.count")->parse("7", "c")), 7);
  EXPECT_EQ(message([&] { s.find("radius_m")->parse("soon", "a.radius_m"); }),
            "a.radius_m: expected a number, got 'soon'");
  EXPECT_EQ(message([&] { s.find("radius_m")->parse("inf", "r"); }), "r: expected a finite number, got 'inf'");
  EXPECT_EQ(message([&] { s.find("inner.count")->parse("1.5", "c"); }), "c: expected an integer, got '1.5'");
  EXPECT_EQ(message([&] { s.find("on")->parse("maybe", "on"); }), "on: expected true or false, got 'maybe'");
  EXPECT_EQ(message([&] { s.find("mode")->parse("slow", "mode"); }), "mode: expected one of fast, careful, got 'slow'");
}

TEST(Options, ChecksBoundsWithOneMessageFormat) {
  const OptionSet<Demo>& s = demo_set();
  EXPECT_EQ(message([&] { s.find("radius_m")->check(-1.0, "x.radius_m"); }),
            "x.radius_m: expected a positive number, got -1");
  EXPECT_EQ(message([&] { s.find("inner.count")->check(11LL, "c"); }), "c: expected an integer in 1..10, got 11");
  EXPECT_EQ(message([&] { s.find("angle_deg")->check(0.0, "a"); }), "a: expected an angle in (0, 180] deg, got 0");
  EXPECT_EQ(message([] { require_non_negative(std::nan(""), "f"); }), "f: expected a non-negative number, got nan");
  EXPECT_EQ(message([] { require_ordered(3.0, 2.0, "lo", "hi"); }), "lo: expected <= hi (2), got 3");
  EXPECT_EQ(message([] { require_count(0, 1, 1LL << 62, "n"); }), "n: expected an integer >= 1, got 0");
  EXPECT_EQ(bounds_expectation(OptionBounds::closed_open(0.0, 45.0), false), "a number in [0, 45)");
  EXPECT_EQ(bounds_expectation(OptionBounds::non_negative().or_infinity(), false), "a non-negative number or inf");
  EXPECT_TRUE(OptionBounds::non_negative().or_infinity().contains(INFINITY));
  EXPECT_FALSE(OptionBounds::non_negative().contains(INFINITY));
  EXPECT_EQ(format_option_number(0.1), "0.1");
  EXPECT_EQ(format_option_number(1e-9), "1e-09");
  EXPECT_EQ(format_option_number(0.1 + 0.2), "0.30000000000000004");  // exact: reads back the same
  Demo d;
  d.inner.count = 0;
  EXPECT_EQ(message([&] { s.validate(d, "demo"); }), "demo.inner.count: expected an integer in 1..10, got 0");
}

TEST(Options, PresetThenOverridesAndIncludedSetsAndScalesWork) {
  const OptionSet<Demo>& s = demo_set();
  Demo d;
  const std::vector<OptionAssignment> given = {
      {"radius_m", 0.75}, {"mode", std::string("careful")}, {"inner.count", 5LL}, {"angle_deg", 90.0}};
  // Step 1: the preset (the selector resets everything, the radius to careful's 2).
  s.apply_preset(d, given);
  EXPECT_EQ(d.resets, 1);
  EXPECT_EQ(d.mode, Mode::careful);
  EXPECT_EQ(d.radius_m, 2.0);
  EXPECT_EQ(d.inner.count, 3);
  // Step 2: the overrides on top (the selector itself is not set again).
  s.apply(d, given);
  EXPECT_EQ(d.resets, 1);
  EXPECT_EQ(d.radius_m, 0.75);
  EXPECT_EQ(d.inner.count, 5);
  EXPECT_NEAR(d.angle_rad, std::numbers::pi / 2.0, 1e-15);
  EXPECT_NEAR(std::get<double>(s.value(d, "angle_deg")), 90.0, 1e-12);
  Demo e;
  s.apply_preset(e, {{"on", false}});
  s.apply(e, {{"on", false}});
  EXPECT_EQ(e.resets, 0);  // no selector given: no reset
  EXPECT_FALSE(e.on);
  EXPECT_EQ(message([&] { s.apply(e, {{"radius_m", 0.0}}, "demo"); }), "demo.radius_m: expected a positive number, got 0");
  EXPECT_EQ(message([&] { s.apply_preset(e, {{"radius", 1.0}}, "demo"); }),
            "demo.radius: expected a declared option, got an unknown name");
  EXPECT_EQ(s.find("inner.count")->cli_flag("x-"), "--x-count");
  EXPECT_EQ(s.find("radius_m")->cli_flag(""), "--radius-m");
}

TEST(Options, AnIncludedSetsPresetAppliesToItsPart) {
  const OptionSet<Outer>& s = outer_set();
  Outer o;
  const std::vector<OptionAssignment> given = {{"gain", 3.0}, {"part.mode", std::string("careful")}, {"part.on", false}};
  s.apply_preset(o, given);
  EXPECT_EQ(o.part.resets, 1);
  EXPECT_EQ(o.part.radius_m, 2.0);
  EXPECT_TRUE(o.part.on);
  EXPECT_EQ(o.gain, 1.0);
  s.apply(o, given);
  EXPECT_FALSE(o.part.on);
  EXPECT_EQ(o.gain, 3.0);
  // The names and member paths of the included fields carry the prefix.
  EXPECT_EQ(s.find("part.inner.count")->path, "part.inner.count");
  EXPECT_EQ(s.find("part.angle_deg")->path, "part.angle_rad");
}

TEST(Options, ReadingAndValidatingGoThroughTheVisitor) {
  const OptionSet<Demo>& s = demo_set();
  Demo d;
  d.radius_m = 0.5;
  d.mode = Mode::careful;
  const auto values = s.values(d);
  ASSERT_EQ(values.size(), s.fields().size());
  EXPECT_EQ(std::get<std::string>(*values[0]), "careful");
  EXPECT_EQ(std::get<double>(*values[1]), 0.5);
  EXPECT_EQ(std::get<long long>(*values[4]), 3);
  d.radius_m = -1.0;
  EXPECT_EQ(message([&] { s.validate(d, "demo"); }), "demo.radius_m: expected a positive number, got -1");
}

TEST(Options, DocsTableHasEveryFieldWithItsDefault) {
  const std::string t = options_markdown(demo_set(), kOptionYaml, "demo");
  EXPECT_NE(t.find("| `demo.radius_m` | a positive number | 1 | a radius |"), std::string::npos) << t;
  EXPECT_NE(t.find("| `demo.inner.count` | an integer in 1..10 | 3 | how many |"), std::string::npos) << t;
  EXPECT_NE(t.find("| `demo.angle_deg` | an angle in (0, 180] deg | 28.6479 |"), std::string::npos) << t;
  const std::string c = options_markdown(demo_set(), kOptionCli, "", "demo-");
  EXPECT_NE(c.find("`--demo-radius-m`"), std::string::npos) << c;
}

}  // namespace
}  // namespace chargenav

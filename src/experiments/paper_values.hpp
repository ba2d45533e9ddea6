#pragma once
/// The paper's reported values (Zhu & Chen 2025, Tables 1-5; SPEC.md section 5),
/// quoted by `reproduce` for comparison only: nothing is computed from them.
#include <limits>
#include <map>
#include <string>
#include <utility>

namespace chargenav::reproduce_detail::paper {

inline constexpr double NA = std::numeric_limits<double>::quiet_NaN();

struct Row {
  double time_s, length_m, nodes, msd_m, cr_pct;  // NaN where the paper gives none
};
/// Table 1 (20x20).
inline const std::map<std::string, Row> kTable1 = {{"reference8", {0.033, 27.38, 72, 0, 37.5}},
                                                   {"traditional", {0.018, 25.97, 126, 0, 30}},
                                                   {"improved", {0.025, 28.31, 106, 0.5, 10}}};
/// Table 2: [planner][map] = {length, time}.
inline const std::map<std::string, std::map<std::string, std::pair<double, double>>> kTable2 = {
    {"traditional", {{"10x10", {14.48, 0.02}}, {"15x15", {15.9, 0.02}}, {"20x20", {25.38, 0.03}}}},
    {"improved", {{"10x10", {17.41, 0.06}}, {"15x15", {16.48, 0.07}}, {"20x20", {25.97, 0.07}}}},
    {"bezier", {{"10x10", {16.4, 0.07}}, {"15x15", {15.76, 0.08}}, {"20x20", {24.81, 0.08}}}}};
/// Table 3: CR % [planner][map].
inline const std::map<std::string, std::map<std::string, double>> kTable3 = {
    {"traditional", {{"10x10", 45}, {"15x15", 35}, {"20x20", 22}}},
    {"improved", {{"10x10", 30}, {"15x15", 16}, {"20x20", 11.76}}}};
/// Table 4 (45x45).
inline const std::map<std::string, Row> kTable4 = {{"traditional", {0.047, 46.9, NA, NA, 7.89}},
                                                   {"reference8", {0.044, 56.21, NA, NA, 27.45}},
                                                   {"improved", {0.131, 51.04, NA, NA, 0}},
                                                   {"bezier", {NA, 48.69, NA, NA, NA}}};
/// Table 5: {travel length m, time s}.
inline const std::map<std::string, std::pair<double, double>> kTable5 = {{"traditional", {40.46, 260.23}},
                                                                         {"improved", {34.88, 178.48}}};

}  // namespace chargenav::reproduce_detail::paper

#pragma once
/// A self-contained HTML replay viewer of one simulated episode (docs/viewer.md).
///
/// `write_viewer()` turns a JSON trace (the text episode_trace_json() writes of the
/// EpisodeTrace that `run_episode(..., &trace)` fills; schema: docs/simulation.md,
/// "Trace schema") into ONE HTML file that needs no
/// network and no other file: the CSS and JavaScript are inline, the trace itself
/// is embedded verbatim as JSON in a `<script type="application/json">` element
/// (the known map travels inside it as `map.rows`), and the page replays the
/// episode on a <canvas>: the map (known obstacles black, unknown obstacles grey
/// until the robot's sensor reveals them), the global paths dashed with their key
/// points, the driven path solid, the robot footprint with its heading, the DWA's
/// candidate trajectories of the current step coloured by score with the chosen one
/// highlighted, the moving obstacles with their tracks, the local target, and the
/// per-step and per-episode metrics, with a timeline, play/pause, speed 0.25x-8x,
/// stepping and keyboard shortcuts.
///
/// URL fragment parameters (`viewer.html#step=40&speed=2`): `step=N`, `speed=S`,
/// `play`, and for automated tests `selftest` (render one step, no animation, then
/// write a JSON report of probed canvas pixels into `<pre id="selftest-result">`)
/// with `probe=x,y;x,y` (world metres). See docs/viewer.md.
#include <string>
#include <string_view>

namespace chargenav {

/// How the viewer opens; every field is only the initial state of a control the
/// user can change in the page.
struct ViewerOptions {
  /// The page title and header; empty = "chargenav replay: <scenario.name>"
  /// (or "chargenav replay" when the trace has no scenario name).
  std::string title;
  /// The step shown on load (clamped to the trace's steps) unless the URL says `#step=N`.
  int initial_step = 0;
  /// Playback speed on load, simulated seconds per wall second, in [0.25, 8]
  /// (the speed menu offers 0.25, 0.5, 1, 2, 4, 8; another value is added to it).
  double speed = 1.0;
  /// Start playing on load (ignored in `#selftest` mode).
  bool autoplay = false;
  /// Initial visibility of the layers that can be toggled in the legend.
  bool show_candidates = true;   ///< the DWA candidate trajectories of the step
  bool show_raw_path = false;    ///< the unsmoothed A* path of the current plan
  bool show_old_paths = true;    ///< superseded global plans (faint)
  bool show_sensor_range = true; ///< the sensor range circle around the robot
  bool show_tracks = true;       ///< moving-obstacle tracks
  /// Length of the moving-obstacle tracks behind each obstacle (simulated
  /// seconds); 0 = the whole history up to the current step. >= 0, finite.
  double track_window_s = 0.0;

  /// Throws InvalidInput naming the field for a value out of range.
  void validate() const;
};

/// Checks that `trace` has what the viewer needs, throwing InvalidInput that names
/// the offending key (e.g. "trace.steps[3].pose: expected [x, y, theta] numbers"):
/// - required: `map` {width, height (positive ints), resolution (> 0), origin [x, y],
///   rows (height strings of width '.'/'#' characters, top row first)} and `steps`
///   (an array, possibly empty, of objects with `t` and `pose` [x, y, theta]);
/// - optional, but checked for type when present: `scenario.start` / `scenario.goal`,
///   `global_paths[i].path` / `raw` / `key_points`, `unknown_cells`, the per-step
///   `moving`, `candidates`, `chosen`, `revealed`, `target`.
/// Everything else in the trace is shown when present and ignored when absent.
/// Throws InvalidInput("trace: not JSON: ...") for text that is not JSON.
void validate_viewer_trace(std::string_view trace_json);

/// The whole HTML document for `trace` (validated first). NB: the embedded JSON
/// escapes every '<' as \u003c so no string in the trace can close the script
/// element; `JSON.parse` and any JSON parser read back exactly `trace`.
/// Invalid UTF-8 in a string of the trace is replaced by U+FFFD.
std::string viewer_html(std::string_view trace_json, const ViewerOptions& opt = {});

/// Writes `viewer_html(trace, opt)` to `html_path` atomically: a temporary file
/// beside the target, then a rename, so a failure never leaves a partial file under
/// the target's name (nor a temporary one). Throws InvalidInput for a bad trace or
/// options (nothing is written), ParseError(html_path, 0, why) when the file cannot
/// be written (e.g. its directory does not exist).
void write_viewer(std::string_view trace_json, const std::string& html_path, const ViewerOptions& opt = {});

/// `write_viewer()` for a trace file (what `chargenav simulate --trace FILE` writes):
/// `chargenav viewer TRACE.json OUT.html` and Python's `chargenav.write_viewer`.
/// Throws ParseError(trace_path, line, why) for a file that is missing, unreadable,
/// empty or not JSON (the line of the syntax error), or that lacks what the viewer
/// needs (line 0; the message names the key, as validate_viewer_trace); InvalidInput
/// for bad options; ParseError(html_path, 0, why) when the page cannot be written.
/// Nothing is written on any failure (a temporary file beside the target is renamed
/// onto it only when the page is complete).
void write_viewer_file(const std::string& trace_path, const std::string& html_path, const ViewerOptions& opt = {});

// The same for a parsed trace (nlohmann::json): render/viewer_json.hpp, inside this
// project only (the installed headers do not depend on nlohmann json).

}  // namespace chargenav

/// `chargenav viewer TRACE.json OUT.html [--title T] [--step N] [--speed S] [--autoplay]`:
/// the replay viewer (docs/viewer.md) of an episode trace written earlier by
/// `chargenav simulate --trace`, so a trace can be looked at after the fact without
/// running the episode again. The work is the library's write_viewer_file().
#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>
#include <string>

#include "chargenav/render/viewer.hpp"
#include "cli_common.hpp"

namespace chargenav::cli {

namespace {

struct ViewerArgs {
  std::string trace;
  std::string out;
  ViewerOptions opt;
  bool quiet = false;
};

int run_viewer(const ViewerArgs& a) {
  // NB: every error (missing or malformed trace, unwritable target) is thrown before
  // OUT.html is touched; main() prints it and exits 2 (docs/cli.md).
  write_viewer_file(a.trace, a.out, a.opt);
  if (!a.quiet) std::cout << "viewer: wrote " << a.out << " (from " << a.trace << ")\n";
  return kExitOk;
}

}  // namespace

Action add_viewer_command(CLI::App& app) {
  auto a = std::make_shared<ViewerArgs>();
  CLI::App* sub = app.add_subcommand(
      "viewer", "Turn an episode trace (simulate --trace) into the self-contained HTML replay viewer (docs/viewer.md)");
  sub->add_option("trace", a->trace, "The episode's JSON trace, as `chargenav simulate --trace FILE` writes it")
      ->required();
  sub->add_option("out", a->out, "The HTML file to write (replaced atomically; nothing is written on an error)")
      ->required();
  sub->add_option("--title", a->opt.title, "Page title (default: \"chargenav replay: <scenario name>\")");
  sub->add_option("--step", a->opt.initial_step, "Step shown on load (clamped; the URL's #step=N wins)")
      ->capture_default_str();
  sub->add_option("--speed", a->opt.speed, "Playback speed on load, in [0.25, 8]")->capture_default_str();
  sub->add_flag("--autoplay", a->opt.autoplay, "Start playing on load");
  sub->add_flag("--quiet", a->quiet, "Print nothing on success");
  return [a] { return run_viewer(*a); };
}

}  // namespace chargenav::cli

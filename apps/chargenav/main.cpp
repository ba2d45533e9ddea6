/// chargenav: the command-line front end. Each subcommand lives in its own
/// cmd_*.cpp; this file only dispatches and turns errors into one line on stderr
/// and a non-zero exit (docs/cli.md lists the exit codes).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <iostream>
#include <map>
#include <string>

#include "chargenav/core/error.hpp"
#include "chargenav_version_text.hpp"  // CHARGENAV_VERSION_TEXT (apps/CMakeLists.txt)
#include "cli_common.hpp"
#include "cmd_merge.hpp"

namespace {
/// The flags renamed by the one-spelling change (issue 11, docs/cli.md): a user's old
/// command line gets the new name instead of CLI11's "arguments were not expected".
const char* renamed_flag(const std::string& arg) {
  static const std::map<std::string, const char*> renamed = {
      {"--robot-radius", "--robot-radius-m"},   {"--timeout", "--timeout-s"},
      {"--corners", "--corner-rule"},           {"--density-radius", "--density-radius-m"},
      {"--ob-radius", "--ob-radius-m"},         {"--min-turn-radius", "--smooth-min-turning-radius-m"},
      {"--smooth-clearance", "--smooth-robot-radius-m"}, {"--smooth-step", "--smooth-sample-step-m"}};
  const auto it = renamed.find(arg.substr(0, arg.find('=')));
  return it == renamed.end() ? nullptr : it->second;
}
}  // namespace

int main(int argc, char** argv) {
  using namespace chargenav;
  for (int i = 1; i < argc; ++i) {
    if (const char* now = renamed_flag(argv[i])) {
      std::cerr << "chargenav: error: " << argv[i] << ": this flag is now " << now << " (docs/cli.md)\n";
      return cli::kExitError;
    }
  }
  CLI::App app{"chargenav: global and local path planning for a Mecanum-wheel mobile charging robot "
               "(Zhu & Chen, Electronics 2025)"};
  app.require_subcommand(1);
  // The version and, when built from a git checkout, its `git describe` (cmake/version.cmake).
  app.set_version_flag("--version", std::string("chargenav ") + CHARGENAV_VERSION_TEXT);
  std::map<CLI::App*, cli::Action> actions;
  auto reg = [&](cli::Action (*add)(CLI::App&)) {
    const std::size_t before = app.get_subcommands({}).size();
    cli::Action a = add(app);
    auto subs = app.get_subcommands({});
    if (subs.size() == before + 1) actions[subs.back()] = std::move(a);
  };
  reg(&cli::add_plan_command);
  reg(&cli::add_compare_command);
  reg(&cli::add_scen_command);
  reg(&cli::add_reproduce_command);
  reg(&cli::add_simulate_command);
  reg(&cli::add_sweep_command);
  reg(&cli::add_merge_command);
  reg(&cli::add_facility_command);
  reg(&cli::add_viewer_command);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : cli::kExitError;
  }
  try {
    for (auto& [sub, action] : actions) {
      if (sub->parsed()) return action();
    }
    std::cerr << "chargenav: error: no command given (see --help)\n";
    return cli::kExitError;
  } catch (const ParseError& e) {
    std::cerr << "chargenav: error: " << e.what() << "\n";
    return cli::kExitError;
  } catch (const InvalidInput& e) {
    std::cerr << "chargenav: error: " << e.what() << "\n";
    return cli::kExitError;
  } catch (const std::exception& e) {
    std::cerr << "chargenav: error: " << e.what() << "\n";
    return cli::kExitError;
  }
}

// irslam: the command-line program (SPEC §8). Wires engine → slam → render, owns files
// and flags. Exit status: 0 success, 2 bad input (message on stderr), 1 internal failure.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <iostream>
#include <string>

#include "apps/cli_hints.h"
#include "apps/commands.h"
#include "apps/output_guard.h"
#include "apps/version.h"
#include "worlds/world_error.h"

int main(int argc, char** argv) {
  using namespace irslam::app;
  CLI::App cli{"irslam — physics-grounded testbed for Scenario Based SLAM with two IR range finders"};
  cli.require_subcommand(1);
  cli.set_help_all_flag("--help-all", "Help for every subcommand");
  cli.set_version_flag("--version", VersionLine(), "The version and the git commit it was built from");

  CommandSet commands;
  RegisterCommands(cli, commands);

  try {
    cli.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return cli.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return cli.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return cli.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "irslam: " << e.what() << "\n" << DidYouMean(cli)
              << "(run 'irslam --help' or 'irslam SUBCOMMAND --help')\n";
    return 2;
  }

  try {
    return commands.Dispatch();
  } catch (const irslam::worlds::WorldError& e) {
    std::cerr << "irslam: " << e.what() << "\n";
    return 2;
  } catch (const UsageError& e) {
    std::cerr << "irslam: " << e.what() << "\n";
    return 2;
  } catch (const OutputError& e) {  // a write the system refused: the data did not arrive
    std::cerr << "irslam: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "irslam: internal error: " << e.what() << "\n";
    return 1;
  }
}

// irslam: the command-line program (SPEC §8). Wires engine → slam → render, owns files
// and flags. Exit status: 0 success, 2 bad input (message on stderr), 1 internal failure.
#include <CLI/CLI.hpp>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <cstdio>
#include <exception>
#include <iostream>
#include <string>

#include "apps/cli_hints.h"
#include "apps/commands.h"
#include "apps/output_guard.h"
#include "apps/version.h"
#include "worlds/world_error.h"

namespace {

// Scenario association copies a branch's filter, and with it a covariance of up to a few
// hundred kilobytes, many times a second. glibc's defaults serve blocks above 128 KiB with
// mmap and give freed memory at the top of the heap back to the kernel, so those copies
// fault their pages in again and again (r2v_05ba1a32_diag, 600 s, scenario: 0.63 CPU s with
// the defaults, 0.54 s with these thresholds). Fixed thresholds keep the memory for reuse;
// they also turn off glibc's adaptive thresholds, which would reach the same state only for
// the sizes already freed once.
void KeepFreedMemoryForReuse() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 64 << 20);
#endif
}

}  // namespace

int main(int argc, char** argv) {
  using namespace irslam::app;
  KeepFreedMemoryForReuse();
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

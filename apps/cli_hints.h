// Did-you-mean hints for mistyped flags and subcommands, from the parser's own option names.
#pragma once

#include <CLI/CLI.hpp>

#include <string>
#include <string_view>

namespace irslam::app {

// Edit distance with adjacent transpositions (optimal string alignment): "--sede" is one
// edit from "--seed".
int EditDistance(std::string_view a, std::string_view b);

// After `cli.parse` threw: one line per argument the parser did not expect, naming the
// closest flag of the subcommand it was given to (or the closest subcommand), e.g.
// "irslam run: unknown option --sede; did you mean --seed?". Empty when nothing is close.
std::string DidYouMean(const CLI::App& cli);

}  // namespace irslam::app

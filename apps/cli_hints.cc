#include "apps/cli_hints.h"

#include <algorithm>
#include <limits>
#include <vector>

namespace irslam::app {
namespace {

// The closest of `candidates` to `word`, if close enough to be a typo: at most a third of the
// word's letters wrong (and at least one edit allowed, at most three).
std::string Closest(const std::string& word, const std::vector<std::string>& candidates) {
  const std::string_view bare = std::string_view(word).substr(word.find_first_not_of('-') == std::string::npos
                                                                 ? 0
                                                                 : word.find_first_not_of('-'));
  const int allowed = std::clamp(static_cast<int>(bare.size()) / 3, 1, 3);
  std::string best;
  int best_distance = std::numeric_limits<int>::max();
  for (const std::string& c : candidates) {
    const int d = EditDistance(word, c);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  return best_distance <= allowed ? best : std::string();
}

std::vector<std::string> FlagNames(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::Option* o : app.get_options()) {
    for (const std::string& l : o->get_lnames()) names.push_back("--" + l);
    for (const std::string& s : o->get_snames()) names.push_back("-" + s);
  }
  return names;
}

// "irslam run": the subcommand chain, the program named irslam whatever argv[0] was.
std::string CommandPath(const CLI::App& app) {
  if (!app.get_parent()) return "irslam";
  return CommandPath(*app.get_parent()) + " " + app.get_name();
}

void Hints(const CLI::App& app, std::string& out) {
  for (std::string arg : app.remaining(false)) {
    const bool flag = !arg.empty() && arg[0] == '-';
    if (flag && arg.find('=') != std::string::npos) arg = arg.substr(0, arg.find('='));
    std::vector<std::string> candidates;
    if (flag) {
      candidates = FlagNames(app);
    } else {
      for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
        candidates.push_back(sub->get_name());
      }
    }
    const std::string best = Closest(arg, candidates);
    if (best.empty()) continue;
    out += CommandPath(app) + ": unknown " + (flag ? "option " : "subcommand ") + arg +
           "; did you mean " + best + "?\n";
  }
  for (const CLI::App* sub : app.get_subcommands()) Hints(*sub, out);
}

}  // namespace

int EditDistance(std::string_view a, std::string_view b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1, 0));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = static_cast<int>(i);
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const int cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[n][m];
}

std::string DidYouMean(const CLI::App& cli) {
  std::string out;
  Hints(cli, out);
  return out;
}

}  // namespace irslam::app

// A one-line progress bar on stderr, drawn only when stderr is a terminal.
#pragma once

#include <string>

namespace irslam::app {

class ProgressBar {
 public:
  explicit ProgressBar(std::string label, bool enabled);
  ~ProgressBar();
  // fraction in [0, 1]; redraws at most ~20 times a second worth of progress steps.
  void Update(double fraction);
  void Finish();

  static bool StderrIsTerminal();

 private:
  std::string label_;
  bool enabled_;
  int last_permille_{-1};
  bool finished_{false};
};

}  // namespace irslam::app

#pragma once

// What reading config.json text says: the UsageError's message, or "(no error)" when the
// text reads. Shared by the config tests (run_config_io_test, run_config_hostile_test).

#include <string>

#include "apps/output_guard.h"
#include "apps/run_config_io.h"

namespace irslam::app {

inline std::string ConfigReadMessage(const std::string& text) {
  try {
    RunConfigFromJson(text, "c.json");
  } catch (const UsageError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace irslam::app

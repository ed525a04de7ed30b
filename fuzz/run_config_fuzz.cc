// Fuzzes the run configuration file (apps/run_config_io.h: config.json, `irslam run --config`)
// and `--set KEY=VALUE`. Any bytes either read as a configuration or are refused with a
// UsageError; a configuration that reads is written back to the same text (the round trip of
// `run --config`), and, when CheckRunnable accepts it in a small room, runs a second of the
// closed loop (physics, controller, estimator and association built from its options)
// without an exception, an assertion or a sanitizer report.
//
// Input: config.json text; or, when its first byte is '#', lines of KEY=VALUE settings
// applied in order to the default configuration (as --set applies them).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "apps/commands.h"
#include "apps/output_guard.h"
#include "apps/run_config_io.h"
#include "apps/run_loop.h"
#include "worlds/world_loader.h"

namespace {

// A 3 m × 2 m room with the default robot and sensors.
const char* const kRoom = R"({
  "name": "fuzz room",
  "walls": [{"points": [[0, 0], [3, 0], [3, 2], [0, 2]], "closed": true}],
  "start": {"x": 1.5, "y": 1.0, "heading_deg": 0}
})";

const irslam::worlds::World& Room() {
  static const irslam::worlds::World world = irslam::worlds::ParseWorld(kRoom, "fuzz-room.json");
  return world;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace irslam;
  const std::string text(reinterpret_cast<const char*>(data), size);
  app::RunConfigFile file;
  try {
    if (!text.empty() && text[0] == '#') {
      std::size_t start = 1;
      while (start <= text.size()) {
        const std::size_t end = std::min(text.find('\n', start), text.size());
        if (end > start) app::ApplySetting(file.config, std::string_view(text).substr(start, end - start));
        start = end + 1;
      }
    } else {
      file = app::RunConfigFromJson(text, "fuzz.json");
    }
  } catch (const app::UsageError&) {
    return 0;  // refused with a message: the reader did its job
  }
  // From here on nothing may throw: the reader said the configuration is valid.
  const std::string json = app::RunConfigToJson(file);
  if (app::RunConfigToJson(app::RunConfigFromJson(json, "fuzz-round-trip.json")) != json) {
    std::abort();  // the writer and the reader disagree
  }
  app::RunConfig config = file.config;
  try {
    app::CheckRunnable(Room(), config);
  } catch (const app::UsageError&) {
    return 0;  // refused before the run, as `irslam run` refuses it (exit 2)
  }
  if (config.association == app::AssociationKind::kScenario &&
      config.estimator == app::EstimatorKind::kNone) {
    return 0;  // `irslam run` refuses this pair (exit 2) before CheckRunnable
  }
  config.duration_s = std::min(config.duration_s, 1.0);
  app::Run(Room(), config);
  return 0;
}

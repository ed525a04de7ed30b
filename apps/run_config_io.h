// A run's configuration as a file and as text: config.json, which every run writes and
// `irslam run --config` reads back, and `--set KEY=VALUE` for any of its keys. Every option
// that changes a result is a key, its unit in its name (`duration_s`, `speed_m_s`), read
// strictly: an unknown key (with the closest known one), a missing key, a wrong type or a
// value out of range is an error naming the file, the key and what is valid.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "apps/run_loop.h"

namespace irslam::app {

// The world a configuration was run in: the path as given and its content's SHA-256.
struct ConfigWorld {
  std::string path;
  std::string sha256;
  std::string name;
};

struct RunConfigFile {
  RunConfig config;
  ConfigWorld world;
  std::string version;  // the irslam that wrote it (VersionLine())
};

// config.json text of `file` (pretty-printed, keys in schema order).
std::string RunConfigToJson(const RunConfigFile& file);

// Limits of a config.json (irslam run writes about 4 KB, 4 levels deep): more is refused.
inline constexpr std::size_t kMaxConfigBytes = 8u << 20;  // a script of 100 000 segments fits
inline constexpr int kMaxConfigDepth = 16;

// Reads config.json text; `where` names the file in messages. Throws UsageError:
//   "out/run/config.json: /estimator/kind: expected one of none, ekf, fej, oc, got \"kalman\""
// Also refused: more than kMaxConfigBytes or kMaxConfigDepth, a key given twice in an object.
RunConfigFile RunConfigFromJson(const std::string& text, const std::string& where);
// The same from the file at `path` (read up to the size limit).
RunConfigFile ReadRunConfigFile(const std::string& path);

// Applies "estimator.scenario.gate_one_beam_chi2=9.21" (a key of config.json with dots; the
// value as JSON, or a bare word for a name). Throws UsageError naming the setting.
void ApplySetting(RunConfig& config, std::string_view setting);

// config.json of a run of `config` in the world read from `world_path`: the path as given,
// its SHA-256, its name, and this program's version. WriteRunConfig writes it to `path`.
std::string RunConfigText(const RunConfig& config, const std::string& world_path,
                          const worlds::World& world);
void WriteRunConfig(const std::filesystem::path& path, const RunConfig& config,
                    const std::string& world_path, const worlds::World& world);

// Every key of config.json's run configuration, dotted ("controller.speed_m_s"), in order.
std::vector<std::string> ConfigKeys();

}  // namespace irslam::app

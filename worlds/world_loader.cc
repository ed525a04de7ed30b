#include "worlds/world_loader.h"

#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include "worlds/json_source.h"
#include "worlds/true_map.h"
#include "worlds/world_schema.h"

namespace irslam::worlds {

World ParseWorld(const std::string& json_text, const std::string& source_name) {
  const Json root = ParseJsonText(json_text, source_name);
  try {
    World world = ReadWorldDocument(root, source_name);
    ValidateWorldGeometry(world);
    return world;
  } catch (const WorldError& e) {
    if (e.pointer().empty()) throw;
    // Where the offending value starts in the text, when the pointer leads to it.
    const std::optional<std::size_t> at = LocateJsonPointer(json_text, e.pointer());
    if (!at) throw;
    const auto [line, column] = LineColumn(json_text, *at);
    throw WorldError(e.file(), e.pointer(),
                     e.detail() + " (line " + std::to_string(line) + ", column " +
                         std::to_string(column) + ")");
  }
}

World LoadWorld(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw WorldError(path + ": expected a world file, got a directory");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw WorldError(path + ": cannot open the world file");
  // Read at most one byte more than a world may have: /dev/zero or a FIFO must not fill
  // the memory before the size check.
  std::string text;
  char chunk[1 << 16];
  while (text.size() <= kMaxJsonBytes && in.read(chunk, sizeof chunk).gcount() > 0) {
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw WorldError(path + ": cannot read the world file");
  return ParseWorld(text, path);
}

}  // namespace irslam::worlds

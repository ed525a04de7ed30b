#include "worlds/world_loader.h"

#include <optional>
#include <string>

#include "core/bounded_read.h"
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
  // At most one byte more than a world may have: ParseWorld refuses the size.
  BoundedRead file = ReadFileAtMost(path, kMaxJsonBytes);
  switch (file.status) {
    case BoundedRead::Status::kDirectory:
      throw WorldError(path + ": expected a world file, got a directory");
    case BoundedRead::Status::kCannotOpen: throw WorldError(path + ": cannot open the world file");
    case BoundedRead::Status::kReadError: throw WorldError(path + ": cannot read the world file");
    case BoundedRead::Status::kOk:
    case BoundedRead::Status::kTooLarge: break;
  }
  return ParseWorld(file.text, path);
}

}  // namespace irslam::worlds

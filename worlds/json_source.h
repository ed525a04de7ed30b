// Reads JSON text into a DOM strictly and within resource limits, and locates values in
// the text for messages (line and column of a JSON pointer).
//
// Private to the worlds module (nlohmann types stay inside worlds/). Errors are WorldErrors
// that name the file and the line and column: syntax errors, numbers that overflow a double,
// repeated keys, and input beyond the limits below — which bound the work and memory any
// input can cost (no recursion deeper than kMaxJsonDepth anywhere: parsing, locating,
// describing or dumping a value).
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace irslam::worlds {

using Json = nlohmann::json;

// A world file is a few KB (the largest shipped one, an apartment, is 6 KB); 16 MiB holds
// the point-count limits of world_schema.h many times over.
inline constexpr std::size_t kMaxJsonBytes = 16u << 20;
// The world schema nests 5 levels (/robot/sensors/0/x, /walls/0/points/3/0); 32 is ample and
// keeps every recursive walk of the DOM shallow.
inline constexpr int kMaxJsonDepth = 32;

// Parses `text` (RFC 8259 JSON; a UTF-8 byte-order mark at the start is skipped). Throws
// WorldError "FILE:LINE:COLUMN: …" or "FILE: /pointer: expected each key once …".
Json ParseJsonText(const std::string& text, const std::string& source_name);

// Byte offset where the value at `pointer` starts in `text`, which ParseJsonText accepted.
// `pointer` is spelled as the schema reader spells it: "/" for the root, raw keys.
std::optional<std::size_t> LocateJsonPointer(const std::string& text, const std::string& pointer);

// 1-based line and column of byte offset `byte` in `text`.
std::pair<int, int> LineColumn(const std::string& text, std::size_t byte);

// "1.5", "\"3,2\"", "[1, 2, 3]", "an object {...}": a value for a message, at most about
// 40 characters, without dumping all of a large value.
std::string DescribeJson(const Json& value);

}  // namespace irslam::worlds

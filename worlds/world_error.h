// The exception thrown for bad world input: a message a person can act on.
#pragma once

#include <stdexcept>
#include <string>

namespace irslam::worlds {

// "file.json: /walls/3/points/2: expected [x, y] in metres, got \"3,2\"". The app turns
// it into exit status 2.
class WorldError : public std::runtime_error {
 public:
  // A complete message (a syntax error "FILE:LINE:COLUMN: …", a file that cannot be read).
  explicit WorldError(const std::string& message) : std::runtime_error(message) {}
  // About the value at JSON pointer `pointer` ("/walls/3/points/2", "/" for the document) of
  // `file`: what() reads "FILE: POINTER: DETAIL". The loader appends the line and column.
  WorldError(std::string file, std::string pointer, std::string detail)
      : std::runtime_error(file + ": " + pointer + ": " + detail),
        file_(std::move(file)),
        pointer_(std::move(pointer)),
        detail_(std::move(detail)) {}

  const std::string& file() const { return file_; }        // "" for a complete message
  const std::string& pointer() const { return pointer_; }  // "" for a complete message
  const std::string& detail() const { return detail_; }

 private:
  std::string file_, pointer_, detail_;
};

}  // namespace irslam::worlds

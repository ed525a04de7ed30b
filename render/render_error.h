// The exception render throws for bad input or a missing tool (ffmpeg, OpenGL context).
//
// Bad input and an unusable environment are reported as RenderError with a message a
// person can act on; the app turns it into exit status 2.
#pragma once

#include <stdexcept>
#include <string>

namespace irslam::render {

class RenderError : public std::runtime_error {
 public:
  explicit RenderError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace irslam::render

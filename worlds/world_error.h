// The exception thrown for bad world input: a message a person can act on.
#pragma once

#include <stdexcept>
#include <string>

namespace irslam::worlds {

// "file.json: /walls/3/points/2: expected [x, y] in metres, got \"3,2\"". The app turns
// it into exit status 2.
class WorldError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace irslam::worlds

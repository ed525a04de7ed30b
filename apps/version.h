// The version the program reports (`irslam --version`, config.json): the project version and
// `git describe` of the source tree at build time.
#pragma once

#include <string>

namespace irslam::app {

std::string ProjectVersion();  // "0.1.0"
std::string GitDescribe();     // "fe54bc0", "v0.2-3-gfe54bc0-dirty", or "no git"
std::string VersionLine();     // "irslam 0.1.0 (git fe54bc0)"

}  // namespace irslam::app

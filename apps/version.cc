#include "apps/version.h"

#include "irslam_version.h"  // generated at build time (cmake/IrslamVersion.cmake)

namespace irslam::app {

std::string ProjectVersion() { return IRSLAM_VERSION; }
std::string GitDescribe() { return IRSLAM_GIT_DESCRIBE; }
std::string VersionLine() { return "irslam " + ProjectVersion() + " (git " + GitDescribe() + ")"; }

}  // namespace irslam::app

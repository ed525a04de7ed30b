# irslam::core — header-only value types shared by every module (Vec2, Pose2, angles,
# seeded random streams). No third-party dependency, so slam may use it (SPEC §2).
add_library(irslam_core INTERFACE)
add_library(irslam::core ALIAS irslam_core)
# Headers are included as "core/pose2.h", "slam/estimator.h": from the source tree when
# building, from <prefix>/include/irslam once installed (cmake/IrslamInstall.cmake).
target_include_directories(irslam_core INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/irslam>)
target_compile_features(irslam_core INTERFACE cxx_std_20)

# irslam::core — header-only value types shared by every module (Vec2, Pose2, angles,
# seeded random streams). No third-party dependency, so slam may use it (SPEC §2).
add_library(irslam_core INTERFACE)
add_library(irslam::core ALIAS irslam_core)
target_include_directories(irslam_core INTERFACE ${PROJECT_SOURCE_DIR})
target_compile_features(irslam_core INTERFACE cxx_std_20)

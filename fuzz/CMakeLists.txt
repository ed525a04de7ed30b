# libFuzzer targets (make fuzz): built with clang, -fsanitize=fuzzer plus the sanitizers of
# IRSLAM_SANITIZE (address,undefined). fuzz/run.sh seeds them from the shipped files.
foreach(target world_loader_fuzz r2v_import_fuzz)
  add_executable(${target} ${target}.cc)
  target_link_libraries(${target} PRIVATE irslam::engine irslam::worlds)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  irslam_warnings(${target})
endforeach()
# The run configuration (config.json, --set): the app library, through a second of the loop.
add_executable(run_config_fuzz run_config_fuzz.cc)
target_link_libraries(run_config_fuzz PRIVATE irslam::app)
target_link_options(run_config_fuzz PRIVATE -fsanitize=fuzzer)
irslam_warnings(run_config_fuzz)

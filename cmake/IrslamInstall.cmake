# `cmake --install BUILD [--prefix PREFIX]` installs irslam as a library and a program:
#   PREFIX/include/irslam/{core,worlds,engine,slam,render,apps}/*.h   (#include "slam/estimator.h")
#   PREFIX/lib/libirslam_*.a and PREFIX/lib/cmake/irslam/              (find_package(irslam))
#   PREFIX/bin/irslam, PREFIX/share/irslam/{worlds,scripts}/
# so that a project outside this tree links the estimator, the loop and the renderer:
#   find_package(irslam 0.1 REQUIRED)
#   target_link_libraries(my_tool PRIVATE irslam::app)   # or irslam::slam alone (Eigen only)
# examples/out_of_tree/ is such a project; tests/apps/install_package_test.sh builds it.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(IRSLAM_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/irslam)
set(IRSLAM_LIBRARIES irslam_core irslam_worlds irslam_engine irslam_slam irslam_render irslam_app)

# irslam::core, irslam::worlds, … under the same names as in this tree.
foreach(target ${IRSLAM_LIBRARIES})
  string(REPLACE "irslam_" "" name ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
endforeach()

# A sanitized build (IRSLAM_SANITIZE) installs libraries instrumented for the sanitizers:
# whatever links them needs the sanitizer runtimes, so the package says so.
if(IRSLAM_SANITIZE)
  foreach(target ${IRSLAM_LIBRARIES})
    target_link_options(${target} INTERFACE "$<INSTALL_INTERFACE:-fsanitize=${IRSLAM_SANITIZE}>")
  endforeach()
endif()

install(TARGETS ${IRSLAM_LIBRARIES} EXPORT irslamTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS irslam RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Every module's headers keep their paths. json_source.h and world_schema.h are private to
# worlds/ (nlohmann types) and stay behind.
foreach(dir core worlds engine slam render apps)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/irslam/${dir}
    FILES_MATCHING PATTERN "*.h"
    PATTERN "json_source.h" EXCLUDE
    PATTERN "world_schema.h" EXCLUDE)
endforeach()

install(EXPORT irslamTargets NAMESPACE irslam:: DESTINATION ${IRSLAM_INSTALL_CMAKEDIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/irslamConfig.cmake.in
  ${PROJECT_BINARY_DIR}/irslamConfig.cmake INSTALL_DESTINATION ${IRSLAM_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/irslamConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/irslamConfig.cmake ${PROJECT_BINARY_DIR}/irslamConfigVersion.cmake
  DESTINATION ${IRSLAM_INSTALL_CMAKEDIR})

# The shipped worlds and the sweep scripts (plots, Slurm).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/worlds/ DESTINATION ${CMAKE_INSTALL_DATADIR}/irslam/worlds
  FILES_MATCHING PATTERN "*.json" PATTERN "*.csv" PATTERN "README.md")
install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/mc_plots.py ${PROJECT_SOURCE_DIR}/scripts/slurm_mc.sh
                 ${PROJECT_SOURCE_DIR}/scripts/slurm_sweep.sh
  DESTINATION ${CMAKE_INSTALL_DATADIR}/irslam/scripts)

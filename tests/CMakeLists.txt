# One folder per module, mirroring the source tree. Listed explicitly: a missing folder fails
# the configure instead of silently dropping its tests.
add_subdirectory(core)
add_subdirectory(worlds)
add_subdirectory(engine)
add_subdirectory(slam)
add_subdirectory(render)
add_subdirectory(apps)

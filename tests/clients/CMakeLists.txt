# Mirrors clients/: one test target per folder.
add_subdirectory(common)
add_subdirectory(mock)
add_subdirectory(relay)
add_subdirectory(robot)
add_subdirectory(screen)
add_subdirectory(station)

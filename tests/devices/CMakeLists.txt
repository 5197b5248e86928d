# Mirrors devices/: one test target per folder.
add_subdirectory(dds)
add_subdirectory(sim)
add_subdirectory(udp)

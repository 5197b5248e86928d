add_subdirectory(api)
add_subdirectory(sim)
add_subdirectory(udp)
add_subdirectory(dds)

add_subdirectory(common)
add_subdirectory(ctl)
add_subdirectory(mock)
add_subdirectory(load)

# Header-only helpers shared by the whole core (invariant checks).
add_library(conav_common INTERFACE)
add_library(conav::common ALIAS conav_common)
target_include_directories(conav_common INTERFACE ${PROJECT_SOURCE_DIR})

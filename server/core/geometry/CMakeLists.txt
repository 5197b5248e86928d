# Poses, circles, bounds, maps (circles and occupancy grids with their distance fields) and the
# built-in scenarios. Eigen only.
add_library(conav_geometry
  distance_field.cc
  map.cc
  occupancy_grid.cc
  scenario.cc
)
add_library(conav::geometry ALIAS conav_geometry)
target_include_directories(conav_geometry PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(conav_geometry PUBLIC Eigen3::Eigen conav::common PRIVATE conav::warnings)

# The stylus in the pilot's hand: the stylus -> (v, omega) mapping and the force back onto its
# axes (seed §IV-B), and the virtual hand that yields to the force. One implementation, used
# by conav-station, conav-sim-haptic and the unicycle study. Eigen only.
add_library(conav_stylus stylus_mapping.cc stylus_hand.cc)
add_library(conav::stylus ALIAS conav_stylus)
target_include_directories(conav_stylus PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(conav_stylus PUBLIC Eigen3::Eigen PRIVATE conav::warnings)

# What every client shares: connecting and the session stream loop, the stylus mapping and
# deadman, maps up and down in parts, the pipelined pilot link, percentiles, the laser as sensed obstacles.
add_library(conav_client_common client_logic.cc connection.cc map_transfer.cc percentiles.cc pilot_link.cc
                                sensed_obstacles.cc)
add_library(conav::client_common ALIAS conav_client_common)
target_include_directories(conav_client_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(conav_client_common PUBLIC conav::proto conav::proto_convert conav::geometry conav::guidance conav::sensing
                      conav::stylus
                      PRIVATE conav::warnings)

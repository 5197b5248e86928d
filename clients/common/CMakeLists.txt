# What every client shares: connecting, authenticating, proto <-> text.
add_library(conav_client_common client_logic.cc connection.cc)
add_library(conav::client_common ALIAS conav_client_common)
target_include_directories(conav_client_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(conav_client_common PUBLIC conav::proto conav::geometry PRIVATE conav::warnings)

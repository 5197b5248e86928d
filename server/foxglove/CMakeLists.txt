# The live Foxglove WebSocket endpoint (Boost.Beast) on a port of its own: sessions in
# Foxglove's own schemas, read through the SessionManager on a thread of its own.
add_library(conav_foxglove
  foxglove_scene.cc
  foxglove_server.cc
)
add_library(conav::foxglove ALIAS conav_foxglove)
target_include_directories(conav_foxglove PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(conav_foxglove
  PUBLIC conav::session conav::proto conav::foxglove_proto
  PRIVATE conav::mcap conav::http Threads::Threads nlohmann_json::nlohmann_json spdlog::spdlog conav::warnings)
# Boost 1.74's Asio under C++20 needs this (its co_await support predates the standard's).
target_compile_definitions(conav_foxglove PRIVATE BOOST_ASIO_DISABLE_CO_AWAIT)

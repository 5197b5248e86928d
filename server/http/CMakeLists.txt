# The operator page: HTTP and a WebSocket (Boost.Beast) on a port of its own, reading sessions
# through the SessionManager as Watch does. The page's files are built into the library.
set(CONAV_PAGE_FILES ${CMAKE_CURRENT_SOURCE_DIR}/www/index.html ${CMAKE_CURRENT_SOURCE_DIR}/www/app.css
    ${CMAKE_CURRENT_SOURCE_DIR}/www/app.js)
# Commas between the files: a ';' would end the shell's command.
string(REPLACE ";" "," CONAV_PAGE_FILE_LIST "${CONAV_PAGE_FILES}")
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/page_assets.cc
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/page_assets.cc
          -DFILES=${CONAV_PAGE_FILE_LIST} -DHEADER=server/http/page_assets.h
          -DNAMESPACE=conav::http -P ${PROJECT_SOURCE_DIR}/cmake/embed_assets.cmake
  DEPENDS ${CONAV_PAGE_FILES} ${PROJECT_SOURCE_DIR}/cmake/embed_assets.cmake
  COMMENT "Embedding the operator page" VERBATIM)
add_library(conav_http
  latest_cameras.cc
  listen_endpoint.cc
  live_feed.cc
  operator_http.cc
  ${CMAKE_CURRENT_BINARY_DIR}/page_assets.cc
)
add_library(conav::http ALIAS conav_http)
target_include_directories(conav_http PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(conav_http
  PUBLIC conav::session conav::report nlohmann_json::nlohmann_json
  PRIVATE Threads::Threads spdlog::spdlog conav::warnings)
# Boost 1.74's Asio under C++20 needs this (its co_await support predates the standard's).
target_compile_definitions(conav_http PRIVATE BOOST_ASIO_DISABLE_CO_AWAIT)

# The pilot's screen (conav-station --screen-listen): a page and a WebSocket (Boost.Beast) that
# show the robot's camera and a status line, fed by the session's WatchCamera and Watch streams.
# The page's files are built into the library.
set(CONAV_SCREEN_FILES ${CMAKE_CURRENT_SOURCE_DIR}/www/screen.html
    ${CMAKE_CURRENT_SOURCE_DIR}/www/screen.css ${CMAKE_CURRENT_SOURCE_DIR}/www/screen.js)
# Commas between the files: a ';' would end the shell's command.
string(REPLACE ";" "," CONAV_SCREEN_FILE_LIST "${CONAV_SCREEN_FILES}")
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/page_assets.cc
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/page_assets.cc
          -DFILES=${CONAV_SCREEN_FILE_LIST} -DHEADER=clients/screen/page_assets.h
          -DNAMESPACE=conav::clients::screen -P ${PROJECT_SOURCE_DIR}/cmake/embed_assets.cmake
  DEPENDS ${CONAV_SCREEN_FILES} ${PROJECT_SOURCE_DIR}/cmake/embed_assets.cmake
  COMMENT "Embedding the pilot's screen" VERBATIM)
add_library(conav_screen STATIC pilot_screen.cc screen_feeds.cc
                                ${CMAKE_CURRENT_BINARY_DIR}/page_assets.cc)
add_library(conav::screen ALIAS conav_screen)
target_include_directories(conav_screen PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(conav_screen PUBLIC conav::client_common PRIVATE nlohmann_json::nlohmann_json
                      Threads::Threads conav::warnings)
# Boost 1.74's Asio under C++20 needs this (its co_await support predates the standard's).
target_compile_definitions(conav_screen PRIVATE BOOST_ASIO_DISABLE_CO_AWAIT)

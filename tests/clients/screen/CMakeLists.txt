conav_add_test(conav_screen_test
  SOURCES pilot_screen_test.cc
  LIBS conav::screen nlohmann_json::nlohmann_json)
target_compile_definitions(conav_screen_test PRIVATE BOOST_ASIO_DISABLE_CO_AWAIT)

conav_add_test(conav_foxglove_test
  SOURCES foxglove_server_test.cc
  LIBS conav::foxglove conav::planning nlohmann_json::nlohmann_json)
target_compile_definitions(conav_foxglove_test PRIVATE BOOST_ASIO_DISABLE_CO_AWAIT)

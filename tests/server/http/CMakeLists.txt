conav_add_test(conav_http_test
  SOURCES latest_cameras_test.cc operator_http_test.cc
  LIBS conav::http conav::planning)
target_compile_definitions(conav_http_test PRIVATE BOOST_ASIO_DISABLE_CO_AWAIT)

conav_add_test(conav_client_common_test
  SOURCES client_logic_test.cc pilot_link_test.cc session_stream_loop_test.cc
  LIBS conav::client_common)

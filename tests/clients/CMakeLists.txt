conav_add_test(conav_clients_test
  SOURCES client_logic_test.cc link_relay_test.cc mock_session_test.cc pilot_link_test.cc
          session_stream_loop_test.cc sim_devices_test.cc
  LIBS conav::client_common conav::link_relay conav_mock_session conav::devices_sim
       conav::service)

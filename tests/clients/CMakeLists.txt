conav_add_test(conav_clients_test
  SOURCES client_logic_test.cc sim_devices_test.cc
  LIBS conav::client_common conav::devices_sim)

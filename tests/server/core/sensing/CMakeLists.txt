conav_add_test(conav_sensing_test
  SOURCES camera_simulator_test.cc scan_circles_test.cc scan_simulator_test.cc
  LIBS conav::sensing)

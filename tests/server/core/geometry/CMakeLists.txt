conav_add_test(conav_geometry_test
  SOURCES angle_test.cc distance_field_test.cc map_test.cc scenario_test.cc
  LIBS conav::geometry)

conav_add_test(conav_robot_test
  SOURCES base_hold_test.cc
  LIBS conav_robot_parts)

conav_add_test(conav_station_test
  SOURCES force_renderer_test.cc
  LIBS conav_station_render)

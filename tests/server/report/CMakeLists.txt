conav_add_test(conav_report_test
  SOURCES grid_image_test.cc plan_svg_test.cc scene_json_test.cc trial_svg_test.cc tree_json_test.cc
  LIBS conav::report PNG::PNG)

# What conav shows people and scripts: SVG figures and JSON exports of plans.
add_library(conav_report
  grid_image.cc
  plan_svg.cc
  scene_json.cc
  scene_svg.cc
  study_json.cc
  svg_canvas.cc
  time_plot_svg.cc
  trial_svg.cc
  tree_json.cc
)
add_library(conav::report ALIAS conav_report)
target_include_directories(conav_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(conav_report
  PUBLIC conav::geometry conav::planning conav::sim conav::config nlohmann_json::nlohmann_json
  PRIVATE PNG::PNG conav::warnings)

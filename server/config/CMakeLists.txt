# Reading config and map files (YAML) into the core's plain structs. Only mains call it.
add_library(conav_config
  grid_map.cc
  map_image.cc
  map_yaml.cc
  pose_text.cc
  study_config.cc
  yaml_fields.cc
)
add_library(conav::config ALIAS conav_config)
target_include_directories(conav_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(conav_config PUBLIC conav::geometry conav::sensing conav::sim nlohmann_json::nlohmann_json
                      PRIVATE yaml-cpp PNG::PNG conav::warnings)

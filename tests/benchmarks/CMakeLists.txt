# Google Benchmark targets: built with everything, run by hand (never timed in tests).
find_package(benchmark REQUIRED)
add_executable(conav_planning_bench planning_bench.cc)
target_link_libraries(conav_planning_bench PRIVATE conav::planning conav::ompl
                      benchmark::benchmark benchmark::benchmark_main conav::warnings)

add_executable(conav_guidance_bench guidance_bench.cc)
target_link_libraries(conav_guidance_bench PRIVATE conav::guidance benchmark::benchmark
                      benchmark::benchmark_main conav::warnings)

add_executable(conav_grid_map_bench grid_map_bench.cc)
target_link_libraries(conav_grid_map_bench PRIVATE conav::config conav::guidance conav::planning
                      conav::ompl benchmark::benchmark benchmark::benchmark_main conav::warnings)
target_compile_definitions(conav_grid_map_bench PRIVATE CONAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(conav_command_path_bench command_path_bench.cc)
target_link_libraries(conav_command_path_bench PRIVATE conav::session conav::server_convert
                      conav::ompl benchmark::benchmark benchmark::benchmark_main conav::warnings)

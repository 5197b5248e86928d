# Tests that run conav's executables as real processes.
conav_add_test(conav_integration_test
  SOURCES conav_sim_plan_test.cc conav_sim_study_test.cc process.cc
  LIBS conav::test_support conav::config nlohmann_json::nlohmann_json)
add_dependencies(conav_integration_test conav-sim)
target_compile_definitions(conav_integration_test PRIVATE
  CONAV_SIM_PATH="$<TARGET_FILE:conav-sim>")

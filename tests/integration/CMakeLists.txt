# Tests that run conav's executables as real processes.
conav_add_test(conav_integration_test
  SOURCES conav_camera_test.cc conav_devices_test.cc conav_server_test.cc conav_sim_plan_test.cc conav_sim_study_test.cc
          conav_failover_test.cc conav_foxglove_test.cc conav_laser_test.cc conav_operator_page_test.cc conav_pilot_screen_test.cc
          conav_restart_test.cc conav_replica_faults_test.cc
          conav_slow_link_test.cc
          conav_stale_state_test.cc
          conav_memory_test.cc
          conav_threads_test.cc
          conav_station_force_test.cc
          conav_tls_test.cc
          conav_ros2_recording_test.cc
          recording_readers.cc
          process.cc
          whole_system.cc
  LIBS conav::test_support conav::proto conav::config conav::devices_dds conav::devices_sim conav::devices_udp conav::store nlohmann_json::nlohmann_json
  LOCK conav_processes
  LABEL integration)
add_dependencies(conav_integration_test conav-sim conav-server conav-ctl conav-mock conav-load conav-robot
                 conav-station conav-sim-haptic conav-sim-robot conav-relay)
target_compile_definitions(conav_integration_test PRIVATE
  CONAV_SIM_PATH="$<TARGET_FILE:conav-sim>"
  CONAV_SERVER_PATH="$<TARGET_FILE:conav-server>"
  CONAV_CTL_PATH="$<TARGET_FILE:conav-ctl>"
  CONAV_MOCK_PATH="$<TARGET_FILE:conav-mock>"
  CONAV_LOAD_PATH="$<TARGET_FILE:conav-load>"
  CONAV_ROBOT_PATH="$<TARGET_FILE:conav-robot>"
  CONAV_STATION_PATH="$<TARGET_FILE:conav-station>"
  CONAV_SIM_HAPTIC_PATH="$<TARGET_FILE:conav-sim-haptic>"
  CONAV_SIM_ROBOT_PATH="$<TARGET_FILE:conav-sim-robot>"
  CONAV_RELAY_PATH="$<TARGET_FILE:conav-relay>"
  CONAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

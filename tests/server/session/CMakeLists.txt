conav_add_test(conav_session_test
  SOURCES auth_throttle_test.cc event_log_test.cc force_limit_test.cc lease_keeper_test.cc resources_test.cc
          session_grid_test.cc session_manager_test.cc session_record_test.cc session_restore_test.cc session_test.cc
          store_take_up_test.cc store_writer_test.cc tree_cache_test.cc
  LIBS conav::session conav::test_support)

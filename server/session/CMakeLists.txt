# Sessions, maps, the tree cache and the planner pool: the service's logic, free of gRPC;
# the session store's interface (its back ends are server/store's).
add_library(conav_session
  api_keys.cc
  auth_throttle.cc
  credentials.cc
  event_log.cc
  force_limit.cc
  grid_id.cc
  lease_keeper.cc
  map_store.cc
  planner_pool.cc
  session.cc
  session_manager.cc
  session_record.cc
  store_take_up.cc
  store_writer.cc
  thread_priority.cc
  tree_cache.cc
)
add_library(conav::session ALIAS conav_session)
target_include_directories(conav_session PUBLIC ${PROJECT_SOURCE_DIR})
find_package(Threads REQUIRED)
find_package(OpenSSL REQUIRED)
target_link_libraries(conav_session PUBLIC conav::guidance conav::planning Threads::Threads
                      PRIVATE OpenSSL::Crypto nlohmann_json::nlohmann_json conav::warnings)

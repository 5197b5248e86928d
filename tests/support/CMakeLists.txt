# Helpers shared by tests: the tree-invariant checker, the allocation counter, a PostgreSQL
# server of the test's own, the rule for missing dependencies (fail in CI, skip elsewhere).
add_library(conav_test_support tree_invariants.cc allocation_counter.cc dependency.cc free_port.cc
                               postgres_server.cc)
add_library(conav::test_support ALIAS conav_test_support)
target_include_directories(conav_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(conav_test_support PUBLIC conav::planning GTest::gtest PRIVATE conav::warnings)

# Helpers shared by tests: the tree-invariant checker, the allocation counter, a PostgreSQL
# server of the test's own.
add_library(conav_test_support tree_invariants.cc allocation_counter.cc free_port.cc
                               postgres_server.cc)
add_library(conav::test_support ALIAS conav_test_support)
target_include_directories(conav_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(conav_test_support PUBLIC conav::planning PRIVATE conav::warnings)

find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per source folder, discovered into CTest.
function(conav_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gmock GTest::gtest_main
                        conav::warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

if(CONAV_BUILD_TESTS)
  add_subdirectory(support)
  add_subdirectory(server/core/geometry)
  add_subdirectory(server/core/planning)
  add_subdirectory(server/core/guidance)
  add_subdirectory(server/config)
  add_subdirectory(server/report)
  add_subdirectory(integration)
endif()
if(CONAV_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per source folder, discovered into CTest.
# LOCK names a resource the tests share (DDS topics, process trees): ctest -j never runs two
# tests holding the same lock at once.
# LABEL is "unit" unless said (tests/integration says "integration": real processes;
# tests/deploy says "deploy": file checks, not built under the sanitizers).
function(conav_add_test name)
  # WHOLE: one ctest entry for the whole binary, for suites that share an expensive fixture
  # (a database server) that each test's own process would start again.
  cmake_parse_arguments(ARG "WHOLE" "LOCK;LABEL" "SOURCES;LIBS" ${ARGN})
  if(NOT ARG_LABEL)
    set(ARG_LABEL unit)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gmock GTest::gtest_main
                        conav::warnings)
  set(lock "")
  if(ARG_LOCK)
    set(lock RESOURCE_LOCK ${ARG_LOCK})
  endif()
  if(ARG_WHOLE)
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES TIMEOUT 300 LABELS ${ARG_LABEL} ${lock})
  else()
    # DISABLED_ tests are studies a benchmark script runs (--gtest_also_run_disabled_tests):
    # not ctest's at all, so no "not run" line stands for a skipped test.
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 TEST_FILTER "-*.DISABLED_*"
                         PROPERTIES TIMEOUT 300 LABELS ${ARG_LABEL} ${lock})
  endif()
endfunction()

if(CONAV_BUILD_TESTS)
  add_subdirectory(support)
  add_subdirectory(server/core/geometry)
  add_subdirectory(server/core/planning)
  add_subdirectory(server/core/guidance)
  add_subdirectory(server/core/sim)
  add_subdirectory(server/core/sensing)
  add_subdirectory(server/config)
  add_subdirectory(server/report)
  add_subdirectory(proto/convert)
  add_subdirectory(server/session)
  add_subdirectory(server/convert)
  add_subdirectory(server/store)
  add_subdirectory(server/mcap)
  add_subdirectory(server/recording)
  add_subdirectory(server/http)
  add_subdirectory(server/foxglove)
  add_subdirectory(server/service)
  add_subdirectory(server/app)
  add_subdirectory(clients)
  add_subdirectory(deploy)
  add_subdirectory(devices)
  add_subdirectory(integration)
endif()
if(CONAV_BUILD_TESTS)
  # The wire by side: proto/ and clients/ include nothing of the server's session layer and
  # no client executable links it (tests/layering.sh reads this build's build.ninja).
  add_test(NAME conav_layering COMMAND bash ${PROJECT_SOURCE_DIR}/tests/layering.sh
                                       ${CMAKE_BINARY_DIR})
  set_tests_properties(conav_layering PROPERTIES LABELS unit)
  # The chaos run of a site (tests/chaos/chaos_run.sh), in CI for 120 s with a fault every
  # 15 s; the benchmark's is 600 s (docs/site.md). Its logs stay in the build folder.
  add_test(NAME conav_chaos_run
           COMMAND sh -c "rm -rf \"$1\" && exec bash \"$2\" --build \"$3\" --out \"$1\" --duration-s 120 --fault-every-s 15"
                   chaos ${CMAKE_BINARY_DIR}/chaos ${PROJECT_SOURCE_DIR}/tests/chaos/chaos_run.sh
                   ${CMAKE_BINARY_DIR})
  set_tests_properties(conav_chaos_run PROPERTIES LABELS "chaos;slow" TIMEOUT 600)
endif()
if(CONAV_FUZZ)
  add_subdirectory(fuzz)
endif()
if(CONAV_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

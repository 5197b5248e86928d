cmake_minimum_required(VERSION 3.25)
project(conav VERSION 0.1.0 DESCRIPTION "Human-robot co-navigation with haptic guidance"
        LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  # Planning and the study are compute-bound; tests run optimised too (checks stay on).
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(CONAV_BUILD_TESTS "Build the unit and integration tests" ON)
option(CONAV_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(CONAV_WERROR "Treat warnings in conav's own code as errors" ON)
option(CONAV_FUZZ "Build the libFuzzer targets in tests/fuzz (clang only)" OFF)
set(CONAV_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined")

# tests/sanitize.sh builds everything this way with clang: sanitizers on every target (so
# libFuzzer's coverage sees the code under test, not only the fuzz target), UBSan fatal.
if(CONAV_SANITIZE)
  add_compile_options(-fsanitize=${CONAV_SANITIZE} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${CONAV_SANITIZE})
endif()
if(CONAV_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Warnings as errors on our own code only: generated code links this target never.
add_library(conav_warnings INTERFACE)
add_library(conav::warnings ALIAS conav_warnings)
# C++ only: idlc's generated C is compiled inside the DDS adapters' target and is not ours.
target_compile_options(conav_warnings INTERFACE $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra
                       -Wpedantic -Wshadow -Wnon-virtual-dtor $<$<BOOL:${CONAV_WERROR}>:-Werror>>)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nanoflann REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(PNG REQUIRED)  # Map images (map_server PNGs).
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)
find_package(prometheus-cpp CONFIG REQUIRED)
# prometheus-cpp serves /metrics with civetweb; conav names and lowers its threads through it.
find_library(CIVETWEB_CPP civetweb-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(Threads REQUIRED)
find_package(CycloneDDS CONFIG REQUIRED)

# OMPL's config gives variables only, and OMPL_LIBRARIES names Boost libraries that exist
# only with extra -dev packages; libompl.so (its first entry) is all we link.
find_package(ompl REQUIRED)
list(GET OMPL_LIBRARIES 0 CONAV_OMPL_LIBRARY)
add_library(conav_ompl INTERFACE)
add_library(conav::ompl ALIAS conav_ompl)
target_include_directories(conav_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
target_link_libraries(conav_ompl INTERFACE ${CONAV_OMPL_LIBRARY} Eigen3::Eigen)

add_subdirectory(proto)
add_subdirectory(server)
add_subdirectory(devices)
add_subdirectory(clients)

if(CONAV_BUILD_TESTS OR CONAV_BUILD_BENCHMARKS)
  enable_testing()
  add_subdirectory(tests)
endif()

# libFuzzer targets (clang only; CONAV_FUZZ=ON, see tests/sanitize.sh). Each has a seed
# corpus in corpus/<name>.
function(conav_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

conav_add_fuzzer(map_yaml_fuzz LIBS conav::config)
conav_add_fuzzer(study_config_fuzz LIBS conav::config)
conav_add_fuzzer(server_config_fuzz LIBS conav_app_support)
conav_add_fuzzer(udp_datagram_fuzz LIBS conav::devices_udp)
conav_add_fuzzer(stream_fuzz LIBS conav::server_convert conav::session)
conav_add_fuzzer(mcap_reader_fuzz LIBS conav::mcap)
conav_add_fuzzer(ros2_cdr_fuzz LIBS conav::mcap)

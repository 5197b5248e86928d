# conav-ctl: sessions and maps from a shell, for people and scripts; a file per subcommand.
add_executable(conav-ctl
  close_session.cc
  convert.cc
  create_session.cc
  ctl_output.cc
  get_map.cc
  get_session.cc
  health.cc
  list_maps.cc
  list_sessions.cc
  main.cc
  replay.cc
  upload_map.cc
  watch.cc
)
target_link_libraries(conav-ctl PRIVATE conav::client_common conav::config conav::report conav::mcap CLI11::CLI11
                      conav::warnings)

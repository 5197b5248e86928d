# conav-ctl: sessions and maps from a shell, for people and scripts.
add_executable(conav-ctl main.cc)
target_link_libraries(conav-ctl PRIVATE conav::client_common conav::config conav::report CLI11::CLI11
                      conav::warnings)

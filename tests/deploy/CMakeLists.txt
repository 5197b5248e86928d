# The deploy files, checked where they cannot run here (no container engine, no cluster):
# parsed, cross-referenced, and the unit files through systemd-analyze verify.
conav_add_test(conav_deploy_test
  SOURCES deploy_files_test.cc
  LIBS conav_app_support yaml-cpp conav::test_support
  LABEL deploy)
add_dependencies(conav_deploy_test conav-server conav-robot conav-station)
target_compile_definitions(conav_deploy_test PRIVATE
  CONAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CONAV_BIN_DIR="$<TARGET_FILE_DIR:conav-server>")

# The gRPC service: translation, validation of untrusted input, status mapping. No decisions.
add_library(conav_service
  conav_service.cc
  translate.cc
)
add_library(conav::service ALIAS conav_service)
target_include_directories(conav_service PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(conav_service PUBLIC conav::session conav::proto PRIVATE conav::warnings)

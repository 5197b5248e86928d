# The gRPC API: generated protobuf and gRPC code, in exactly one target, without our warnings.
add_library(conav_proto conav/v1/conav.proto conav/v1/echo.proto grpc/health/v1/health.proto)
add_library(conav::proto ALIAS conav_proto)
target_link_libraries(conav_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
target_include_directories(conav_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
protobuf_generate(TARGET conav_proto LANGUAGE cpp
                  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
                  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
protobuf_generate(TARGET conav_proto LANGUAGE grpc
                  GENERATE_EXTENSIONS .grpc.pb.h .grpc.pb.cc
                  PLUGIN protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
                  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
                  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
add_subdirectory(convert)

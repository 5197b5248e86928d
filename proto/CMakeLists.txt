# The gRPC API: generated protobuf and gRPC code, in exactly one target, without our
# warnings.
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

# Foxglove's own schemas (github.com/foxglove/schemas, package foxglove), for the Foxglove
# WebSocket endpoint: protobuf code only (no services, so no gRPC), built only by what links
# it. A target of its own, defined here: protobuf_generate names its outputs after the folder
# that calls it, and the schemas import each other as foxglove/NAME.proto.
add_library(conav_foxglove_proto
  foxglove/ArrowPrimitive.proto
  foxglove/Color.proto
  foxglove/CompressedImage.proto
  foxglove/CubePrimitive.proto
  foxglove/CylinderPrimitive.proto
  foxglove/FrameTransform.proto
  foxglove/FrameTransforms.proto
  foxglove/KeyValuePair.proto
  foxglove/LaserScan.proto
  foxglove/LinePrimitive.proto
  foxglove/ModelPrimitive.proto
  foxglove/Point3.proto
  foxglove/Pose.proto
  foxglove/PoseInFrame.proto
  foxglove/Quaternion.proto
  foxglove/SceneEntity.proto
  foxglove/SceneEntityDeletion.proto
  foxglove/SceneUpdate.proto
  foxglove/SpherePrimitive.proto
  foxglove/TextPrimitive.proto
  foxglove/TriangleListPrimitive.proto
  foxglove/Vector3.proto)
add_library(conav::foxglove_proto ALIAS conav_foxglove_proto)
target_link_libraries(conav_foxglove_proto PUBLIC protobuf::libprotobuf)
target_include_directories(conav_foxglove_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
protobuf_generate(TARGET conav_foxglove_proto LANGUAGE cpp
                  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
                  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})

add_subdirectory(convert)

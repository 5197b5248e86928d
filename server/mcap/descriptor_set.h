#pragma once

#include <string>

#include <google/protobuf/descriptor.h>

namespace conav::mcap {

/// A serialized google.protobuf.FileDescriptorSet with the message's file and every file it
/// imports, imports first: the schema of a `protobuf` channel, in MCAP and in Foxglove's
/// WebSocket protocol alike.
std::string descriptor_set(const google::protobuf::Descriptor* d);

}  // namespace conav::mcap

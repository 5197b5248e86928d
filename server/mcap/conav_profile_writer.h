#pragma once

#include "server/mcap/recording_writer.h"

namespace conav::mcap {

/// A `conav`-profile recording: each topic a protobuf channel whose schema is the message's
/// FileDescriptorSet (MCAP's `protobuf` encoding), messages written as they come.
class ConavProfileWriter final : public RecordingWriter {
 public:
  ConavProfileWriter(const std::string& path, const StringMap& session);
  void write(Topic topic, std::uint64_t log_ns, std::string_view data) override;
  void close() override { writer_.close(); }
  std::uint64_t bytes_written() const override { return writer_.bytes_written(); }

 private:
  McapWriter writer_;
  std::uint16_t channels_[kTopicCount] = {};
};

}  // namespace conav::mcap

#include "server/mcap/conav_profile_writer.h"

#include <map>

#include "conav/v1/conav.pb.h"
#include "foxglove/CompressedImage.pb.h"
#include "server/mcap/descriptor_set.h"

namespace conav::mcap {
namespace {

const google::protobuf::Descriptor* message_of(Topic t) {
  switch (t) {
    case Topic::kPilotCommand:
      return v1::PilotCommand::descriptor();
    case Topic::kGuidance:
      return v1::GuidanceReply::descriptor();
    case Topic::kRobotState:
      return v1::RobotState::descriptor();
    case Topic::kDrive:
      return v1::DriveCommand::descriptor();
    case Topic::kSnapshot:
      return v1::SessionSnapshot::descriptor();
    case Topic::kObstacles:
      return v1::UpdateObstaclesRequest::descriptor();
    case Topic::kTree:
    case Topic::kPath:
      return v1::TreeResponse::descriptor();
    case Topic::kMap:
      return v1::Map::descriptor();
    case Topic::kScan:
      return v1::LaserScan::descriptor();
    case Topic::kCamera:
      return foxglove::CompressedImage::descriptor();
  }
  return nullptr;
}

}  // namespace

ConavProfileWriter::ConavProfileWriter(const std::string& path, const StringMap& session)
    : writer_(path) {
  std::map<std::string, std::uint16_t> schemas;
  for (std::size_t i = 0; i < kTopicCount; ++i) {
    const auto* d = message_of(static_cast<Topic>(i));
    const std::string name = d->full_name();
    if (!schemas.contains(name))
      schemas[name] = writer_.add_schema(name, "protobuf", descriptor_set(d));
    channels_[i] = writer_.add_channel(schemas[name], kTopicNames[i], "protobuf");
  }
  writer_.add_metadata("conav.session", session);
}

void ConavProfileWriter::write(Topic topic, std::uint64_t log_ns, std::string_view data) {
  writer_.write(channels_[static_cast<int>(topic)], log_ns, log_ns, data);
}

}  // namespace conav::mcap

#include "server/mcap/recording_writer.h"

#include <stdexcept>

#include "server/mcap/conav_profile_writer.h"
#include "server/mcap/ros2_profile_writer.h"

namespace conav::mcap {

Profile profile_named(std::string_view name) {
  if (name == "conav") return Profile::kConav;
  if (name == "ros2") return Profile::kRos2;
  throw std::invalid_argument("profile must be conav or ros2, not '" + std::string(name) + "'");
}

std::unique_ptr<RecordingWriter> open_recording(const std::string& path,
                                                const RecordingOptions& options,
                                                const StringMap& session) {
  if (options.profile == Profile::kRos2) {
    return std::make_unique<Ros2ProfileWriter>(path, options, session);
  }
  return std::make_unique<ConavProfileWriter>(path, session);
}

}  // namespace conav::mcap

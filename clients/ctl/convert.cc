// conav-ctl convert IN.mcap OUT.mcap --profile ros2|conav: a recording in the other profile;
// no server.
#include <cstdio>

#include "clients/ctl/ctl.h"
#include "server/mcap/mcap_reader.h"
#include "server/mcap/recording_writer.h"
#include "server/mcap/ros2_reading.h"

namespace conav::ctl {
namespace {

struct Options {
  std::string in, out, profile = "ros2", cmd_vel_type = "twist";
};

int run(const Options& o) {
  mcap::RecordingOptions format;
  format.profile = mcap::profile_named(o.profile);
  format.cmd_vel_stamped = o.cmd_vel_type == "twist-stamped";
  const mcap::McapFile read = mcap::read_mcap(o.in);
  // A ros2 recording goes through conav's messages too: the one form both writers take.
  const mcap::McapFile in = read.profile == "ros2" ? mcap::conav_messages_of_ros2(read) : read;
  std::uint16_t any = 0;
  if (!in.channel(mcap::kGuidanceTopic, &any) && !in.channel(mcap::kRobotStateTopic, &any)) {
    throw std::runtime_error(o.in + " is not a conav recording (no " + mcap::kGuidanceTopic +
                             " or " + mcap::kRobotStateTopic + " channel)");
  }
  const auto meta = in.metadata.find("conav.session");
  const auto writer = mcap::open_recording(
      o.out, format, meta == in.metadata.end() ? mcap::StringMap{} : meta->second);
  std::size_t written = 0, skipped = 0;
  for (const mcap::McapFile::Message& m : in.messages) {
    const auto ch = in.channels.find(m.channel_id);
    const auto topic = ch == in.channels.end() ? std::nullopt : mcap::topic_named(ch->second.topic);
    if (!topic) {
      ++skipped;  // Not conav's.
      continue;
    }
    writer->write(*topic, m.log_time_ns, m.data);
    ++written;
  }
  writer->close();
  std::printf("%s: %zu messages from %s (%s profile)", o.out.c_str(), written, o.in.c_str(),
              read.profile.empty() ? "conav" : read.profile.c_str());
  if (skipped > 0) std::printf(", %zu on other topics left out", skipped);
  std::printf("\n");
  return 0;
}

}  // namespace

Command add_convert(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* c = app.add_subcommand("convert", "Write a recording in the other profile");
  c->add_option("in", o->in, "The recording (.mcap)")->required()->check(CLI::ExistingFile);
  c->add_option("out", o->out, "The file to write (.mcap)")->required();
  c->add_option("--profile", o->profile, "ros2 (what ros2 bag reads) or conav")
      ->check(CLI::IsMember({"ros2", "conav"}));
  c->add_option("--cmd-vel-type", o->cmd_vel_type, "ros2: /cmd_vel as twist or twist-stamped")
      ->check(CLI::IsMember({"twist", "twist-stamped"}));
  return {c, [o](Ctl&) { return run(*o); }};
}

}  // namespace conav::ctl

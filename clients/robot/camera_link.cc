#include "clients/robot/camera_link.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>

#include "clients/common/cancel_on_stop.h"
#include "clients/common/connection.h"
#include "conav/v1/conav.grpc.pb.h"

namespace conav::clients {
namespace {

using Steady = std::chrono::steady_clock;

double unix_now_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace

CameraLinkCounts relay_camera(devices::dds::DdsCamera& camera,
                              const std::shared_ptr<grpc::Channel>& channel,
                              const std::string& session, const std::string& token,
                              const CameraLinkOptions& o, const std::atomic<bool>& stop) {
  using namespace std::chrono_literals;
  CameraLinkCounts counts;
  auto stub = v1::CoNav::NewStub(channel);
  const double bytes_per_s = o.max_kbps * 1000.0 / 8.0;
  std::uint64_t seen = 0, seq = 0;
  bool failing = false;
  while (!stop) {
    grpc::ClientContext ctx;
    authorize(ctx, session, token);
    v1::CameraSummary summary;
    const auto writer = stub->Camera(&ctx, &summary);
    ++counts.streams;
    // A Write blocked on a stalled link must not hold a stopping robot.
    const CancelOnStop canceller(ctx, stop);
    double budget = bytes_per_s;  // A full second's worth to start with.
    Steady::time_point refilled = Steady::now();
    // Frames by a bucket too, at max_fps and holding 1.5: a camera at exactly the cap whose
    // frames come a little early or late (a tick's jitter) is not cut to half its rate, and
    // over any second no more than max_fps (+ 1.5) go.
    double frame_tokens = 1.0;
    bool broken = false;
    v1::CameraFrame frame;
    while (!stop && !broken) {
      const auto image = camera.wait_newer(seen, 200ms);
      if (!image) continue;
      seen = image->seq;
      const Steady::time_point now = Steady::now();
      const double elapsed_s = std::chrono::duration<double>(now - refilled).count();
      budget = std::min(bytes_per_s, budget + bytes_per_s * elapsed_s);
      frame_tokens = std::min(1.5, frame_tokens + o.max_fps * elapsed_s);
      refilled = now;
      if (frame_tokens < 1.0) {
        ++counts.skipped_rate;
        continue;
      }
      const auto size = static_cast<double>(image->data->size());
      if (size > budget) {
        ++counts.skipped_budget;
        continue;
      }
      budget -= size;
      frame_tokens -= 1.0;
      frame.set_seq(++seq);
      frame.set_image_stamp_s(image->stamp_s);
      frame.set_format(image->format);
      frame.set_data(*image->data);
      frame.set_sent_s(unix_now_s());
      // Blocks while the link is full; meanwhile newer frames replace this one's successor.
      if (!writer->Write(frame)) {
        broken = true;
        break;
      }
      ++counts.sent;
      if (failing) std::printf("conav-robot: camera: frames reach the server again\n");
      failing = false;
    }
    writer->WritesDone();
    const grpc::Status s = writer->Finish();
    if (!broken) break;
    if (!failing) {
      std::printf("conav-robot: camera: the stream broke (%s); opening it again in 1 s\n",
                  describe(s).c_str());
    }
    failing = true;
    std::fflush(stdout);
    for (int i = 0; i < 10 && !stop; ++i) std::this_thread::sleep_for(100ms);
  }
  return counts;
}

void print_camera_counts(const CameraLinkCounts& c, const devices::dds::DdsCamera& camera) {
  std::printf(
      "conav-robot: camera: %llu frames received, %llu refused as malformed; %llu sent, %llu "
      "skipped for the frame rate, %llu for the bandwidth; %llu streams\n",
      static_cast<unsigned long long>(camera.accepted()),
      static_cast<unsigned long long>(camera.rejected()), static_cast<unsigned long long>(c.sent),
      static_cast<unsigned long long>(c.skipped_rate),
      static_cast<unsigned long long>(c.skipped_budget),
      static_cast<unsigned long long>(c.streams));
}

}  // namespace conav::clients

#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "server/mcap/mcap_writer.h"

namespace conav::mcap {

/// An MCAP file read whole (conav-ctl replay's input): every record of its data section in
/// order, messages taken out of their chunks (uncompressed chunks only, each CRC checked).
/// A file whose writer never closed it (a crash) is read up to its last whole record.
struct McapFile {
  struct Schema {
    std::string name, encoding, data;
  };
  struct Channel {
    std::uint16_t schema_id = 0;
    std::string topic, message_encoding;
    StringMap metadata;
  };
  struct Message {
    std::uint16_t channel_id = 0;
    std::uint32_t sequence = 0;
    std::uint64_t log_time_ns = 0, publish_time_ns = 0;
    std::string data;
  };
  std::string profile, library;
  std::map<std::uint16_t, Schema> schemas;
  std::map<std::uint16_t, Channel> channels;
  std::vector<Message> messages;  ///< In file order (log time within each channel).
  std::map<std::string, StringMap> metadata;
  bool complete = false;  ///< It ends with a footer and the magic (the writer closed it).
  std::uint64_t summary_message_count = 0;  ///< The Statistics record's (complete files).
  std::size_t chunks = 0;

  /// The channel with `topic`, or nullptr.
  const Channel* channel(const std::string& topic, std::uint16_t* id = nullptr) const;
};

/// @throws std::runtime_error naming the file: unreadable, not MCAP, a record that overruns,
///   a chunk whose CRC is wrong or that is compressed.
McapFile read_mcap(const std::string& path);
/// The same from the file's bytes; `name` names it in messages.
McapFile parse_mcap(std::string_view bytes, const std::string& name);

}  // namespace conav::mcap

#include "server/mcap/mcap_reader.h"

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string_view>

namespace conav::mcap {
namespace {

constexpr std::string_view kMagic("\x89MCAP0\r\n", 8);

/// Reads little-endian fields from a span, refusing to run past its end.
class Cursor {
 public:
  Cursor(std::string_view bytes, const std::string& what) : b_(bytes), what_(what) {}
  bool done() const { return at_ >= b_.size(); }
  std::size_t left() const { return b_.size() - at_; }
  template <class T>
  T get() {
    need(sizeof(T));
    T v = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) {
      v |= static_cast<T>(static_cast<T>(static_cast<std::uint8_t>(b_[at_ + i])) << (8 * i));
    }
    at_ += sizeof(T);
    return v;
  }
  std::string_view bytes(std::uint64_t n) {
    need(n);
    const std::string_view out = b_.substr(at_, n);
    at_ += n;
    return out;
  }
  std::string str() { return std::string(bytes(get<std::uint32_t>())); }
  StringMap map() {
    Cursor m(bytes(get<std::uint32_t>()), what_);
    StringMap out;
    while (!m.done()) {
      std::string k = m.str();
      out[k] = m.str();
    }
    return out;
  }
  std::string_view rest() { return bytes(left()); }

 private:
  void need(std::uint64_t n) const {
    if (n > left()) throw std::runtime_error(what_ + ": a record runs past its end");
  }
  std::string_view b_;
  std::size_t at_ = 0;
  std::string what_;
};

void read_records(std::string_view bytes, const std::string& what, McapFile& f, bool in_chunk,
                  bool* ended);

void read_record(std::uint8_t op, std::string_view content, const std::string& what, McapFile& f,
                 bool* ended) {
  Cursor c(content, what);
  switch (op) {
    case 0x01:
      f.profile = c.str();
      f.library = c.str();
      break;
    case 0x03: {
      const auto id = c.get<std::uint16_t>();
      McapFile::Schema s;
      s.name = c.str();
      s.encoding = c.str();
      s.data = c.str();
      f.schemas[id] = std::move(s);
      break;
    }
    case 0x04: {
      const auto id = c.get<std::uint16_t>();
      McapFile::Channel ch;
      ch.schema_id = c.get<std::uint16_t>();
      ch.topic = c.str();
      ch.message_encoding = c.str();
      ch.metadata = c.map();
      f.channels[id] = std::move(ch);
      break;
    }
    case 0x05: {
      McapFile::Message m;
      m.channel_id = c.get<std::uint16_t>();
      m.sequence = c.get<std::uint32_t>();
      m.log_time_ns = c.get<std::uint64_t>();
      m.publish_time_ns = c.get<std::uint64_t>();
      m.data = std::string(c.rest());
      if (!f.channels.contains(m.channel_id)) {
        throw std::runtime_error(what + ": a message on channel " + std::to_string(m.channel_id) +
                                 " before its Channel record");
      }
      f.messages.push_back(std::move(m));
      break;
    }
    case 0x06: {
      c.get<std::uint64_t>();  // Start and end time: the messages carry theirs.
      c.get<std::uint64_t>();
      const auto size = c.get<std::uint64_t>();
      const auto crc = c.get<std::uint32_t>();
      const std::string compression = c.str();
      const std::string_view records = c.bytes(c.get<std::uint64_t>());
      if (!compression.empty()) {
        throw std::runtime_error(what + ": a chunk compressed with '" + compression +
                                 "' (conav writes and reads uncompressed chunks)");
      }
      if (records.size() != size || (crc != 0 && crc32(0, records) != crc)) {
        throw std::runtime_error(what + ": a chunk's size or CRC is wrong");
      }
      ++f.chunks;
      read_records(records, what, f, true, ended);
      break;
    }
    case 0x0B:
      f.summary_message_count = c.get<std::uint64_t>();
      break;
    case 0x0C: {
      std::string name = c.str();
      f.metadata[name] = c.map();
      break;
    }
    case 0x0F:
      *ended = true;
      break;
    default:
      break;  // Indexes, offsets, attachments: what they point at is read in order anyway.
  }
}

void read_records(std::string_view bytes, const std::string& what, McapFile& f, bool in_chunk,
                  bool* ended) {
  Cursor c(bytes, what);
  while (!c.done() && !*ended) {
    if (!in_chunk && c.left() < 9) return;  // A file cut mid-record: keep what came whole.
    const auto op = c.get<std::uint8_t>();
    const auto length = c.get<std::uint64_t>();
    if (!in_chunk && length > c.left()) return;
    read_record(op, c.bytes(length), what, f, ended);
  }
}

}  // namespace

const McapFile::Channel* McapFile::channel(const std::string& topic, std::uint16_t* id) const {
  for (const auto& [i, ch] : channels) {
    if (ch.topic == topic) {
      if (id) *id = i;
      return &ch;
    }
  }
  return nullptr;
}

McapFile read_mcap(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return parse_mcap(s.str(), path);
}

McapFile parse_mcap(std::string_view bytes, const std::string& path) {
  if (bytes.size() < kMagic.size() || bytes.substr(0, 8) != kMagic) {
    throw std::runtime_error(path + " is not an MCAP file (no magic)");
  }
  McapFile f;
  bool ended = false;
  read_records(bytes.substr(8), path, f, false, &ended);
  if (ended && bytes.size() >= 8 + 8 + 29 && bytes.substr(bytes.size() - 8) == kMagic) {
    // The statistics, from the summary the footer points at.
    Cursor footer(bytes.substr(bytes.size() - 8 - 20, 20), path);
    const auto summary_start = footer.get<std::uint64_t>();
    const std::size_t summary_end = bytes.size() - 8 - 29;
    if (summary_start > 0 && summary_start < summary_end) {
      bool summary_ended = false;
      McapFile summary;
      read_records(bytes.substr(summary_start, summary_end - summary_start), path, summary, false,
                   &summary_ended);
      f.summary_message_count = summary.summary_message_count;
    }
    f.complete = true;
  }
  return f;
}

}  // namespace conav::mcap

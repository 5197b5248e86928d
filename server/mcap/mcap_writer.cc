#include "server/mcap/mcap_writer.h"

#include "server/core/common/crc32.h"

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace conav::mcap {
namespace {

constexpr std::string_view kMagic("\x89MCAP0\r\n", 8);

enum Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// Little-endian fields, as the specification's.
template <class T>
void put(std::string& b, T v) {
  for (std::size_t i = 0; i < sizeof(T); ++i) b.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void put_str(std::string& b, std::string_view s) {
  put<std::uint32_t>(b, static_cast<std::uint32_t>(s.size()));
  b.append(s);
}
void put_map(std::string& b, const StringMap& m) {
  std::string body;
  for (const auto& [k, v] : m) {
    put_str(body, k);
    put_str(body, v);
  }
  put_str(b, body);
}
std::string record(Op op, std::string_view content) {
  std::string r;
  r.reserve(9 + content.size());
  r.push_back(static_cast<char>(op));
  put<std::uint64_t>(r, content.size());
  r.append(content);
  return r;
}

}  // namespace

McapWriter::McapWriter(const std::string& path, Options options)
    : path_(path), options_(std::move(options)) {
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) {
    throw std::runtime_error("cannot create " + path + ": " + std::strerror(errno));
  }
  out(kMagic);
  std::string header;
  put_str(header, options_.profile);
  put_str(header, options_.library);
  out(record(kHeader, header));
}

McapWriter::~McapWriter() {
  if (file_ == nullptr) return;
  try {
    close();
  } catch (const std::exception&) {
    // The owner has been told by the write that failed; a destructor cannot say more.
  }
}

void McapWriter::fail(const std::string& what) {
  broken_ = true;
  throw std::runtime_error("cannot write " + path_ + ": " + what);
}

void McapWriter::out(std::string_view bytes) {
  if (broken_) fail("an earlier write failed");
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) fail(std::strerror(errno));
  offset_ += bytes.size();
  data_crc_ = crc32(data_crc_, bytes);
}

std::uint16_t McapWriter::add_schema(const std::string& name, const std::string& encoding,
                                     std::string_view data) {
  flush_chunk();  // Records outside chunks keep their order with the messages before them.
  const auto id = static_cast<std::uint16_t>(schema_records_.size() + 1);
  std::string c;
  put<std::uint16_t>(c, id);
  put_str(c, name);
  put_str(c, encoding);
  put_str(c, data);
  schema_records_.push_back(record(kSchema, c));
  out(schema_records_.back());
  return id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, const std::string& topic,
                                      const std::string& message_encoding,
                                      const StringMap& metadata) {
  if (schema_id > schema_records_.size()) {
    throw std::invalid_argument("MCAP: no schema " + std::to_string(schema_id));
  }
  flush_chunk();
  const std::uint16_t id = channels_++;
  std::string c;
  put<std::uint16_t>(c, id);
  put<std::uint16_t>(c, schema_id);
  put_str(c, topic);
  put_str(c, message_encoding);
  put_map(c, metadata);
  channel_records_.push_back(record(kChannel, c));
  out(channel_records_.back());
  channel_counts_[id] = 0;
  return id;
}

void McapWriter::add_metadata(const std::string& name, const StringMap& metadata) {
  flush_chunk();
  std::string c;
  put_str(c, name);
  put_map(c, metadata);
  const std::string r = record(kMetadata, c);
  metadata_index_.emplace_back(name, offset_);
  metadata_lengths_.push_back(r.size());
  out(r);
}

void McapWriter::write(std::uint16_t channel, std::uint64_t log_ns, std::uint64_t publish_ns,
                       std::string_view data) {
  if (channel >= channels_) {
    throw std::invalid_argument("MCAP: no channel " + std::to_string(channel));
  }
  if (broken_) fail("an earlier write failed");
  if (chunk_.empty()) chunk_start_ns_ = chunk_end_ns_ = log_ns;
  chunk_start_ns_ = std::min(chunk_start_ns_, log_ns);
  chunk_end_ns_ = std::max(chunk_end_ns_, log_ns);
  chunk_index_[channel].emplace_back(log_ns, chunk_.size());
  chunk_.push_back(static_cast<char>(kMessage));
  put<std::uint64_t>(chunk_, 2 + 4 + 8 + 8 + data.size());
  put<std::uint16_t>(chunk_, channel);
  put<std::uint32_t>(chunk_, sequence_[channel]++);
  put<std::uint64_t>(chunk_, log_ns);
  put<std::uint64_t>(chunk_, publish_ns);
  chunk_.append(data);
  start_ns_ = message_count_ == 0 ? log_ns : std::min(start_ns_, log_ns);
  end_ns_ = std::max(end_ns_, log_ns);
  ++message_count_;
  ++channel_counts_[channel];
  if (chunk_.size() >= options_.chunk_bytes) flush_chunk();
}

void McapWriter::flush_chunk() {
  if (chunk_.empty()) return;
  ChunkIndex index{chunk_start_ns_, chunk_end_ns_, offset_, 0, 0, chunk_.size(), {}};
  std::string c;
  put<std::uint64_t>(c, chunk_start_ns_);
  put<std::uint64_t>(c, chunk_end_ns_);
  put<std::uint64_t>(c, chunk_.size());  // Uncompressed size.
  put<std::uint32_t>(c, crc32(0, chunk_));
  put_str(c, "");  // No compression: any reader opens it without a codec.
  put<std::uint64_t>(c, chunk_.size());
  c.append(chunk_);
  const std::string chunk_record = record(kChunk, c);
  index.length = chunk_record.size();
  chunk_.clear();  // Before out(): a failed write must not be retried with the same bytes.
  auto entries = std::move(chunk_index_);
  chunk_index_.clear();
  out(chunk_record);
  const std::uint64_t indexes_start = offset_;
  for (const auto& [channel, list] : entries) {
    std::string m;
    put<std::uint16_t>(m, channel);
    put<std::uint32_t>(m, static_cast<std::uint32_t>(list.size() * 16));
    for (const auto& [t, at] : list) {
      put<std::uint64_t>(m, t);
      put<std::uint64_t>(m, at);
    }
    index.index_offsets[channel] = offset_;
    out(record(kMessageIndex, m));
  }
  index.index_length = offset_ - indexes_start;
  chunks_.push_back(std::move(index));
}

void McapWriter::close() {
  if (file_ == nullptr) return;
  try {
    flush_chunk();
    std::string end;
    put<std::uint32_t>(end, data_crc_);
    out(record(kDataEnd, end));

    // The summary, group by group, each group's place kept for the summary offsets.
    const std::uint64_t summary_start = offset_;
    data_crc_ = 0;  // From here on the running CRC is the summary's.
    std::vector<std::tuple<Op, std::uint64_t, std::uint64_t>> groups;
    auto group = [&](Op op, const std::vector<std::string>& records) {
      if (records.empty()) return;
      const std::uint64_t start = offset_;
      for (const std::string& r : records) out(r);
      groups.emplace_back(op, start, offset_ - start);
    };
    group(kSchema, schema_records_);
    group(kChannel, channel_records_);
    std::string stats;
    put<std::uint64_t>(stats, message_count_);
    put<std::uint16_t>(stats, static_cast<std::uint16_t>(schema_records_.size()));
    put<std::uint32_t>(stats, channels_);
    put<std::uint32_t>(stats, 0);  // Attachments.
    put<std::uint32_t>(stats, static_cast<std::uint32_t>(metadata_index_.size()));
    put<std::uint32_t>(stats, static_cast<std::uint32_t>(chunks_.size()));
    put<std::uint64_t>(stats, start_ns_);
    put<std::uint64_t>(stats, end_ns_);
    std::string counts;
    for (const auto& [channel, n] : channel_counts_) {
      put<std::uint16_t>(counts, channel);
      put<std::uint64_t>(counts, n);
    }
    put_str(stats, counts);
    group(kStatistics, {record(kStatistics, stats)});
    std::vector<std::string> chunk_indexes;
    for (const ChunkIndex& ci : chunks_) {
      std::string c;
      put<std::uint64_t>(c, ci.start_ns);
      put<std::uint64_t>(c, ci.end_ns);
      put<std::uint64_t>(c, ci.offset);
      put<std::uint64_t>(c, ci.length);
      std::string offsets;
      for (const auto& [channel, at] : ci.index_offsets) {
        put<std::uint16_t>(offsets, channel);
        put<std::uint64_t>(offsets, at);
      }
      put_str(c, offsets);
      put<std::uint64_t>(c, ci.index_length);
      put_str(c, "");
      put<std::uint64_t>(c, ci.records_size);  // Compressed size: the same, uncompressed.
      put<std::uint64_t>(c, ci.records_size);
      chunk_indexes.push_back(record(kChunkIndex, c));
    }
    group(kChunkIndex, chunk_indexes);
    std::vector<std::string> metadata_indexes;
    for (std::size_t i = 0; i < metadata_index_.size(); ++i) {
      std::string m;
      put<std::uint64_t>(m, metadata_index_[i].second);
      put<std::uint64_t>(m, metadata_lengths_[i]);
      put_str(m, metadata_index_[i].first);
      metadata_indexes.push_back(record(kMetadataIndex, m));
    }
    group(kMetadataIndex, metadata_indexes);
    const std::uint64_t offsets_start = offset_;
    for (const auto& [op, start, length] : groups) {
      std::string so;
      put<std::uint8_t>(so, op);
      put<std::uint64_t>(so, start);
      put<std::uint64_t>(so, length);
      out(record(kSummaryOffset, so));
    }
    // The footer's CRC covers the summary through the footer's own offsets fields.
    std::string footer;
    footer.push_back(static_cast<char>(kFooter));
    put<std::uint64_t>(footer, 8 + 8 + 4);
    put<std::uint64_t>(footer, summary_start);
    put<std::uint64_t>(footer, offsets_start);
    put<std::uint32_t>(footer, crc32(data_crc_, footer));
    out(footer);
    out(kMagic);
    if (std::fflush(file_) != 0) fail(std::strerror(errno));
  } catch (...) {
    std::fclose(file_);
    file_ = nullptr;
    throw;
  }
  const int rc = std::fclose(file_);
  file_ = nullptr;
  if (rc != 0) fail(std::strerror(errno));
}

}  // namespace conav::mcap

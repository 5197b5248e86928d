#pragma once

#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "server/core/common/crc32.h"

namespace conav::mcap {

/// String-to-string pairs, as MCAP's Channel and Metadata records carry them.
using StringMap = std::map<std::string, std::string>;

/// Writes an MCAP file (https://mcap.dev/spec, major version 0): the header, schemas and
/// channels at the top of the data section, messages in uncompressed chunks of about
/// `chunk_bytes` each followed by their message indexes, then a summary section (schemas,
/// channels, statistics, chunk indexes, metadata indexes), its summary offsets and the
/// footer, so that indexed readers can seek. CRCs: each chunk's records, the data section and
/// the summary. Not thread-safe: one writer thread owns it.
class McapWriter {
 public:
  struct Options {
    std::size_t chunk_bytes = 256 * 1024;
    std::string profile;  ///< "" : no well-known profile (protobuf channels need none).
    std::string library = "conav";
  };

  /// Creates (or truncates) `path`.
  /// @throws std::runtime_error naming the path and the system's reason.
  McapWriter(const std::string& path, Options options);
  McapWriter(const std::string& path) : McapWriter(path, Options{}) {}
  /// Closes the file if close() was not called (a summary is written when it can be).
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// Returns the schema's id (from 1). `encoding` e.g. "protobuf", with `data` a serialized
  /// google.protobuf.FileDescriptorSet.
  std::uint16_t add_schema(const std::string& name, const std::string& encoding,
                           std::string_view data);
  /// Returns the channel's id (from 0).
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic,
                            const std::string& message_encoding, const StringMap& metadata = {});
  void add_metadata(const std::string& name, const StringMap& metadata);
  /// One message; times in nanoseconds (log_time: when it was recorded).
  /// @throws std::invalid_argument for an unknown channel; std::runtime_error when the file
  ///   cannot be written (a full disk): the writer is unusable then.
  void write(std::uint16_t channel_id, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
             std::string_view data);
  /// Writes the last chunk, the summary and the footer. @throws std::runtime_error.
  void close();

  std::uint64_t bytes_written() const { return offset_; }
  std::uint64_t messages() const { return message_count_; }

 private:
  struct ChunkIndex {
    std::uint64_t start_ns, end_ns, offset, length, index_length, records_size;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
  };
  void out(std::string_view bytes);  // To the file, counted and CRC'd.
  void flush_chunk();
  void fail(const std::string& what);

  std::string path_;
  Options options_;
  std::FILE* file_ = nullptr;
  bool broken_ = false;
  std::uint64_t offset_ = 0;
  std::uint32_t data_crc_ = 0;  ///< Running CRC of everything written, for the data section.
  std::vector<std::string> schema_records_, channel_records_;
  std::vector<std::pair<std::string, std::uint64_t>> metadata_index_;  ///< name, offset.
  std::vector<std::uint64_t> metadata_lengths_;
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
  std::uint16_t channels_ = 0;
  // The open chunk: its records, and each channel's (log time, offset in records).
  std::string chunk_;
  std::uint64_t chunk_start_ns_ = 0, chunk_end_ns_ = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::vector<ChunkIndex> chunks_;
  std::uint64_t message_count_ = 0, start_ns_ = 0, end_ns_ = 0;
  std::map<std::uint16_t, std::uint32_t> sequence_;
};

using conav::crc32;  // server/core/common/crc32.h: the chunks' and the summary's CRC.

}  // namespace conav::mcap

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "server/mcap/mcap_reader.h"
#include "server/mcap/mcap_writer.h"
#include "tests/support/dependency.h"

namespace conav::mcap {
namespace {

/// This process's scratch folder, removed when it exits.
const std::filesystem::path& scratch() {
  static const struct Scratch {
    std::filesystem::path dir =
        std::filesystem::temp_directory_path() / ("conav_mcap_test_" + std::to_string(::getpid()));
    Scratch() { std::filesystem::create_directories(dir); }
    ~Scratch() { std::filesystem::remove_all(dir); }
  } s;
  return s.dir;
}

std::string temp_file(const std::string& name) { return (scratch() / name).string(); }

std::string bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

/// 3 channels on 2 schemas, `n` messages each, small chunks: several of them.
std::string a_recording(const std::string& name, int n) {
  const std::string path = temp_file(name);
  McapWriter::Options o;
  o.chunk_bytes = 1000;
  McapWriter w(path, o);
  const auto a = w.add_schema("test.A", "protobuf", std::string("\x0a\x01x", 3));
  const auto b = w.add_schema("test.B", "protobuf", "");
  const auto c0 = w.add_channel(a, "/a", "protobuf", {{"k", "v"}});
  const auto c1 = w.add_channel(b, "/b", "protobuf");
  const auto c2 = w.add_channel(a, "/c", "protobuf");
  w.add_metadata("conav.session", {{"session_id", "s-1"}});
  for (int i = 0; i < n; ++i) {
    const auto t = static_cast<std::uint64_t>(1'000'000'000 + i * 1000);
    std::string text = "a";
    text += std::to_string(i);  // Not "a" + string: GCC 12's -Wrestrict misfires on that.
    w.write(c0, t, t, text);
    w.write(c1, t + 1, t, std::string(40, 'b'));
    w.write(c2, t + 2, t, "");
  }
  w.close();
  return path;
}

TEST(McapTest, WhatIsWrittenIsReadBackInOrderWithSchemasChannelsAndMetadata) {
  const McapFile f = read_mcap(a_recording("round_trip.mcap", 100));
  EXPECT_TRUE(f.complete);
  EXPECT_EQ(f.library, "conav");
  ASSERT_EQ(f.schemas.size(), 2u);
  EXPECT_EQ(f.schemas.at(1).name, "test.A");
  EXPECT_EQ(f.schemas.at(1).data, std::string("\x0a\x01x", 3));
  ASSERT_EQ(f.channels.size(), 3u);
  EXPECT_EQ(f.channels.at(0).metadata.at("k"), "v");
  EXPECT_EQ(f.channels.at(2).schema_id, 1);
  ASSERT_EQ(f.messages.size(), 300u);
  EXPECT_EQ(f.summary_message_count, 300u);
  EXPECT_GT(f.chunks, 5u) << "1,000-byte chunks";
  for (int i = 0; i < 100; ++i) {
    const McapFile::Message& m = f.messages[3 * i];
    EXPECT_EQ(m.channel_id, 0);
    EXPECT_EQ(m.sequence, static_cast<std::uint32_t>(i));
    std::string a = "a";
    a += std::to_string(i);
    EXPECT_EQ(m.data, a);
    EXPECT_EQ(m.log_time_ns, static_cast<std::uint64_t>(1'000'000'000 + i * 1000));
  }
  EXPECT_EQ(f.metadata.at("conav.session").at("session_id"), "s-1");
}

TEST(McapTest, TheFileHasTheSpecsFrameMagicFooterAndSummaryOffsets) {
  const std::string bytes = bytes_of(a_recording("frame.mcap", 10));
  const std::string magic("\x89MCAP0\r\n", 8);
  EXPECT_EQ(bytes.substr(0, 8), magic);
  EXPECT_EQ(bytes.substr(bytes.size() - 8), magic);
  // Footer: opcode 0x02, length 20, summary start, summary offset start, CRC.
  const std::string footer = bytes.substr(bytes.size() - 8 - 29, 29);
  ASSERT_EQ(static_cast<unsigned char>(footer[0]), 0x02);
  auto u64 = [&](std::size_t at) {
    std::uint64_t v = 0;
    for (int i = 7; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
    return v;
  };
  const std::size_t footer_at = bytes.size() - 8 - 29;
  const std::uint64_t summary_start = u64(footer_at + 9);
  const std::uint64_t offsets_start = u64(footer_at + 17);
  ASSERT_LT(summary_start, offsets_start);
  ASSERT_LT(offsets_start, footer_at);
  EXPECT_EQ(static_cast<unsigned char>(bytes[summary_start]), 0x03) << "schemas first";
  EXPECT_EQ(static_cast<unsigned char>(bytes[offsets_start]), 0x0E) << "a summary offset";
  // The footer's CRC: the summary through the footer's offset fields.
  std::uint32_t crc = 0;
  for (int i = 3; i >= 0; --i)
    crc = (crc << 8) | static_cast<unsigned char>(bytes[footer_at + 25 + i]);
  EXPECT_EQ(
      crc, crc32(0, std::string_view(bytes).substr(summary_start, footer_at + 25 - summary_start)));
  EXPECT_EQ(crc32(0, "123456789"), 0xCBF43926u) << "the CRC-32 check value";
}

TEST(McapTest, ACorruptChunkIsAnErrorAndACutFileIsReadToItsLastWholeRecord) {
  const std::string path = a_recording("corrupt.mcap", 50);
  std::string bytes = bytes_of(path);
  const std::size_t in_first_chunk = bytes.find("a3");
  ASSERT_NE(in_first_chunk, std::string::npos);
  std::string corrupt = bytes;
  corrupt[in_first_chunk] = 'z';
  write_bytes(path, corrupt);
  EXPECT_THROW(read_mcap(path), std::runtime_error);

  // A recorder that died: no summary, no footer, half a chunk at the end.
  write_bytes(path, bytes.substr(0, bytes.size() / 2));
  const McapFile cut = read_mcap(path);
  EXPECT_FALSE(cut.complete);
  EXPECT_GT(cut.messages.size(), 0u);
  EXPECT_LT(cut.messages.size(), 150u);
  write_bytes(path, "not an mcap file");
  EXPECT_THROW(read_mcap(path), std::runtime_error);
}

TEST(McapTest, AFullDiskIsAnErrorThatNamesTheFileAndTheReason) {
  CONAV_REQUIRE(std::filesystem::exists("/dev/full"), "/dev/full");
  McapWriter::Options o;
  o.chunk_bytes = 100;
  McapWriter w("/dev/full", o);
  const auto s = w.add_schema("x", "protobuf", "");
  const auto c = w.add_channel(s, "/x", "protobuf");
  try {
    // stdio buffers: the error comes when a buffer's worth has gone out.
    for (int i = 0; i < 100'000; ++i) w.write(c, i, i, std::string(100, 'x'));
    w.close();
    FAIL() << "no error from a full disk";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/full"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No space left"), std::string::npos) << e.what();
  }
  EXPECT_THROW(w.write(c, 1, 1, "x"), std::runtime_error) << "unusable after a failure";
}

TEST(McapTest, UnknownChannelsAndSchemasAreRefused) {
  McapWriter w(temp_file("refused.mcap"));
  EXPECT_THROW(w.write(0, 1, 1, "x"), std::invalid_argument);
  EXPECT_THROW(w.add_channel(3, "/x", "protobuf"), std::invalid_argument);
}

}  // namespace
}  // namespace conav::mcap

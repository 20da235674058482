/**
 * @brief The index part of the bag pre-check (bag_file_check.h): index entries and chunk
 * positions that point where no record starts, and the bounded chunk decompression
 * (bag_chunk_decompression.h) it uses.
 */
#include <gtest/gtest.h>
#include <ins_ndt_fdie/bag_source.h>

#include <bag_chunk_decompression.h>
#include <bag_file_check.h>
#include "bag_fixtures.h"

#include <bzlib.h>
#include <rosbag/bag.h>
#include <roslz4/lz4s.h>

#include <cstring>
#include <fstream>

using namespace ins_ndt_fdie;

namespace {

std::string tempPath(const std::string& name) { return ::testing::TempDir() + "/" + name; }

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void writeFile(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(bytes.data(), bytes.size());
}

/** A bag of 20 IMU messages in two chunks, compressed with `compression`. */
std::string writeImuBag(const std::string& name, rosbag::compression::CompressionType compression) {
  const std::string path = tempPath(name);
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  bag.setCompression(compression);
  bag.setChunkThreshold(2000);
  for (int i = 0; i < 20; ++i) {
    const auto imu = test::makeImu(100.0 + 0.01 * i);
    bag.write("/imu/data", imu.header.stamp, imu);
  }
  bag.close();
  return path;
}

/** The byte at which the data of the first top-level record whose header has `op` starts. */
size_t dataOfFirstRecord(const std::string& bag, char op) {
  const std::string op_field = std::string("op=") + op;
  for (size_t at = bag.find('\n') + 1; at + 8 <= bag.size();) {
    uint32_t header_length = 0, data_length = 0;
    std::memcpy(&header_length, bag.data() + at, 4);
    std::memcpy(&data_length, bag.data() + at + 4 + header_length, 4);
    const std::string header = bag.substr(at + 4, header_length);
    if (header.find(op_field) != std::string::npos) return at + 8 + header_length;
    at += 8 + header_length + data_length;
  }
  return std::string::npos;
}

size_t imuMessagesOf(const std::string& path) {
  TopicMap topics;
  topics.topic_by_role = {{"imu", "/imu/data"}};
  BagSource source(path, topics);
  size_t messages = 0;
  while (source.next()) ++messages;
  return messages;
}

struct IndexCorruption {
  std::string name;
  rosbag::compression::CompressionType compression;
  uint32_t offset_change;  ///< added to the first index entry's offset
  std::string error_part;
};

class BagIndexCheck : public ::testing::TestWithParam<IndexCorruption> {};

}  // namespace

TEST_P(BagIndexCheck, AnIndexEntryOffTheMessageRecordsIsFoundAndTheBagReadWithoutIt) {
  const auto& corruption = GetParam();
  const std::string good = writeImuBag(corruption.name + "_good.bag", corruption.compression);
  EXPECT_EQ(bagRecordLengthError(good), "");
  EXPECT_EQ(imuMessagesOf(good), 20u);

  std::string bytes = readFile(good);
  const size_t index_data = dataOfFirstRecord(bytes, 0x04);
  ASSERT_NE(index_data, std::string::npos);
  uint32_t offset = 0;
  std::memcpy(&offset, bytes.data() + index_data + 8, 4);  // entry 0: time (8 bytes), offset
  offset += corruption.offset_change;
  std::memcpy(&bytes[index_data + 8], &offset, 4);
  const std::string bad = tempPath(corruption.name + ".bag");
  writeFile(bad, bytes);

  const std::string error = bagRecordLengthError(bad);
  EXPECT_NE(error.find(corruption.error_part), std::string::npos) << error;
  EXPECT_EQ(imuMessagesOf(bad), 20u);  // the chunk scanner reads every message without the index
}

INSTANTIATE_TEST_SUITE_P(
    Offsets, BagIndexCheck,
    ::testing::Values(IndexCorruption{"lz4_past_the_chunk", rosbag::compression::LZ4, 134215410u,
                                      "where no message record starts"},
                      IndexCorruption{"lz4_inside_a_record", rosbag::compression::LZ4, 1u,
                                      "where no message record starts"},
                      IndexCorruption{"plain_inside_a_record", rosbag::compression::Uncompressed,
                                      3u, "where no message record starts"},
                      IndexCorruption{"bz2_inside_a_record", rosbag::compression::BZ2, 5u,
                                      "where no message record starts"}),
    [](const auto& info) { return info.param.name; });

TEST(BagIndexCheck, AChunkPositionOffTheChunksIsFound) {
  std::string bytes = readFile(writeImuBag("chunk_pos_good.bag", rosbag::compression::LZ4));
  const std::string field = "chunk_pos=";
  const size_t at = bytes.rfind(field);  // the last chunk info record's chunk_pos field
  ASSERT_NE(at, std::string::npos);
  uint64_t chunk_pos = 0;
  std::memcpy(&chunk_pos, bytes.data() + at + field.size(), 8);
  chunk_pos += 2;
  std::memcpy(&bytes[at + field.size()], &chunk_pos, 8);
  const std::string bad = tempPath("chunk_pos_bad.bag");
  writeFile(bad, bytes);
  EXPECT_EQ(bagRecordLengthError(bad), "a chunk info's chunk_pos " + std::to_string(chunk_pos) +
                                           " is not the start of a chunk");
  EXPECT_EQ(imuMessagesOf(bad), 20u);
}

// decompressBagChunk: the exact content, or nothing when the header's size is wrong.

class ChunkDecompression : public ::testing::TestWithParam<std::string> {};

std::string compressed(const std::string& compression, const std::string& content) {
  std::string out(content.size() * 2 + 1024, '\0');
  unsigned int out_size = static_cast<unsigned int>(out.size());
  std::string input = content;
  if (compression == "lz4") {
    EXPECT_EQ(roslz4_buffToBuffCompress(input.data(), input.size(), out.data(), &out_size, 6),
              ROSLZ4_OK);
  } else if (compression == "bz2") {
    EXPECT_EQ(BZ2_bzBuffToBuffCompress(out.data(), &out_size, input.data(), input.size(), 9, 0, 30),
              BZ_OK);
  } else {
    return content;
  }
  out.resize(out_size);
  return out;
}

TEST_P(ChunkDecompression, GivesTheContentOnlyForTheRightSize) {
  std::string content;
  for (int i = 0; i < 20000; ++i) content += std::to_string(i % 977) + ",";  // > one 64 KB step
  const std::string data = compressed(GetParam(), content);
  const uint32_t size = static_cast<uint32_t>(content.size());
  const auto out = decompressBagChunk(GetParam(), data, size);
  ASSERT_TRUE(out.has_value());
  EXPECT_EQ(*out, content);
  EXPECT_FALSE(decompressBagChunk(GetParam(), data, size - 1).has_value());
  EXPECT_FALSE(decompressBagChunk(GetParam(), data, 0xFFFFFFF0u).has_value());  // no 4 GB buffer
  EXPECT_FALSE(decompressBagChunk(GetParam(), data.substr(0, data.size() / 2), size).has_value());
}

INSTANTIATE_TEST_SUITE_P(Compressions, ChunkDecompression, ::testing::Values("none", "lz4", "bz2"));

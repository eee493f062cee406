#include "eval/video_writer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace rsim::eval {
namespace {

using ::testing::AnyOf;
using ::testing::Eq;
using ::testing::HasSubstr;

std::filesystem::path TempVideo(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("rsim_video_writer_test_" + std::to_string(::getpid()) + "_" + name + ".mp4");
}

TEST(VideoWriterTest, WritesAndReadsBack25Frames) {
  const std::filesystem::path path = TempVideo("25");
  constexpr int kWidth = 64, kHeight = 48;
  {
    VideoWriter writer;
    writer.Open(path, kWidth, kHeight, 10.0);
    EXPECT_TRUE(writer.is_open());
    EXPECT_THAT(writer.codec(), AnyOf(Eq("avc1"), Eq("mp4v")));
    std::vector<std::uint8_t> rgb(kWidth * kHeight * 3);
    for (int i = 0; i < 25; ++i) {
      for (std::size_t p = 0; p < rgb.size(); p += 3) {
        rgb[p] = static_cast<std::uint8_t>(i * 10);  // red ramps with the frame number
        rgb[p + 1] = static_cast<std::uint8_t>(p % 251);
        rgb[p + 2] = 40;
      }
      writer.Write(rgb);
    }
    EXPECT_EQ(writer.frames(), 25);
    writer.Close();
    EXPECT_FALSE(writer.is_open());
    writer.Close();  // closing twice is harmless
  }
  EXPECT_GT(std::filesystem::file_size(path), 0u);
  EXPECT_EQ(VideoWriter::CountFrames(path), 25);
  std::filesystem::remove(path);
}

TEST(VideoWriterTest, RefusesBadUse) {
  VideoWriter writer;
  std::vector<std::uint8_t> rgb(64 * 48 * 3);
  EXPECT_THROW(writer.Write(rgb), VideoError);
  EXPECT_THROW(writer.Open(TempVideo("odd"), 63, 48, 10), VideoError);
  EXPECT_THROW(writer.Open(TempVideo("fps"), 64, 48, 0), VideoError);
  const std::filesystem::path missing = "/nonexistent-rsim-folder/video.mp4";
  try {
    writer.Open(missing, 64, 48, 10);
    FAIL() << "opened a video in a missing folder";
  } catch (const VideoError& e) {
    EXPECT_THAT(e.what(), HasSubstr(missing.string()));
  }
  const std::filesystem::path path = TempVideo("size");
  writer.Open(path, 64, 48, 10);
  EXPECT_THROW(writer.Write(std::vector<std::uint8_t>(10)), VideoError);
  EXPECT_THROW(writer.Open(path, 64, 48, 10), VideoError);
  writer.Close();
  std::filesystem::remove(path);
  EXPECT_THROW(VideoWriter::CountFrames(missing), VideoError);
}

}  // namespace
}  // namespace rsim::eval

#pragma once

// Episode videos: RGB frames from sim::Renderer written to an .mp4 through OpenCV's FFmpeg back
// end. H.264 ("avc1") where this OpenCV build can encode it, else MPEG-4 Part 2 ("mp4v"); codec()
// says which one a file got.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>

#include "core/error.h"

namespace rsim::eval {

// A video that cannot be opened, written or read; the message names the file.
class VideoError : public Error {
 public:
  using Error::Error;
};

class VideoWriter {
 public:
  VideoWriter();
  // Closes the file if still open (errors are swallowed: call Close() to see them).
  ~VideoWriter();

  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // Creates (or truncates) `path`, normally an .mp4, for width x height frames at `fps`. Tries
  // H.264 ("avc1") first and falls back to "mp4v" if this OpenCV/FFmpeg build cannot open an
  // H.264 encoder (OpenCV prints its own warning for the failed attempt). Throws VideoError
  // (with the path) if a writer is already open, the size or fps is not positive, the width or
  // height is odd (H.264 needs even sizes), or neither codec opens (e.g. a missing folder).
  void Open(const std::filesystem::path& path, int width, int height, double fps);

  // Appends one frame: HWC RGB, width * height * 3 bytes, row 0 = top (sim::Renderer's layout).
  // Converted to BGR in a buffer reused across frames. Throws VideoError if not open or the
  // frame has the wrong size.
  void Write(std::span<const std::uint8_t> rgb);

  // Finishes and closes the file (the .mp4 index is written here). Does nothing if not open.
  // Throws VideoError if OpenCV fails while finishing the file.
  void Close();

  bool is_open() const;
  // Frames written since Open().
  int frames() const { return frames_; }
  // "avc1" or "mp4v": the codec Open() got; empty before Open().
  const std::string& codec() const { return codec_; }
  const std::filesystem::path& path() const { return path_; }

  // Decodes `path` with cv::VideoCapture and returns how many frames it holds (by reading them
  // all, not from the container's estimate). Throws VideoError if the file cannot be opened.
  static int CountFrames(const std::filesystem::path& path);

 private:
  struct State;  // OpenCV objects, kept out of this header
  std::unique_ptr<State> state_;
  std::filesystem::path path_;
  std::string codec_;
  int width_ = 0;
  int height_ = 0;
  int frames_ = 0;
};

}  // namespace rsim::eval

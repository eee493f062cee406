#include "eval/video_writer.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

namespace rsim::eval {

struct VideoWriter::State {
  cv::VideoWriter writer;
  cv::Mat bgr;  // reused for every frame
};

VideoWriter::VideoWriter() : state_(std::make_unique<State>()) {}

VideoWriter::~VideoWriter() {
  try {
    Close();
  } catch (const std::exception&) {
    // A destructor must not throw; Close() reports the error to callers who ask.
  }
}

bool VideoWriter::is_open() const { return state_->writer.isOpened(); }

void VideoWriter::Open(const std::filesystem::path& path, int width, int height, double fps) {
  const std::string where = path.string() + ": ";
  if (is_open()) {
    throw VideoError(where + "a video writer is already open on " + path_.string());
  }
  if (width <= 0 || height <= 0 || width % 2 != 0 || height % 2 != 0) {
    throw VideoError(where + "video size " + std::to_string(width) + "x" + std::to_string(height) +
                     " must be positive and even");
  }
  if (!(fps > 0)) throw VideoError(where + "fps " + std::to_string(fps) + " must be positive");

  const cv::Size size(width, height);
  std::string failures;
  for (const char* codec : {"avc1", "mp4v"}) {
    const int fourcc = cv::VideoWriter::fourcc(codec[0], codec[1], codec[2], codec[3]);
    try {
      if (state_->writer.open(path.string(), cv::CAP_FFMPEG, fourcc, fps, size, true)) {
        path_ = path;
        codec_ = codec;
        width_ = width;
        height_ = height;
        frames_ = 0;
        state_->bgr.create(height, width, CV_8UC3);
        return;
      }
      failures += std::string(failures.empty() ? "" : ", ") + codec + " did not open";
    } catch (const cv::Exception& e) {
      failures += std::string(failures.empty() ? "" : ", ") + codec + ": " + e.what();
    }
  }
  throw VideoError(where + "cannot open a video writer (" + failures +
                   "); does the folder exist and is it writable?");
}

void VideoWriter::Write(std::span<const std::uint8_t> rgb) {
  if (!is_open()) throw VideoError(path_.string() + ": Write on a video that is not open");
  const std::size_t expected =
      static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_) * 3;
  if (rgb.size() != expected) {
    throw VideoError(path_.string() + ": frame of " + std::to_string(rgb.size()) + " bytes; a " +
                     std::to_string(width_) + "x" + std::to_string(height_) + " RGB frame has " +
                     std::to_string(expected));
  }
  // cv::Mat has no const view: the input is only read (cvtColor's source).
  const cv::Mat source(height_, width_, CV_8UC3, const_cast<std::uint8_t*>(rgb.data()));
  try {
    cv::cvtColor(source, state_->bgr, cv::COLOR_RGB2BGR);
    state_->writer.write(state_->bgr);
  } catch (const cv::Exception& e) {
    throw VideoError(path_.string() + ": writing frame " + std::to_string(frames_) +
                     " failed: " + e.what());
  }
  ++frames_;
}

void VideoWriter::Close() {
  if (!is_open()) return;
  try {
    state_->writer.release();
  } catch (const cv::Exception& e) {
    throw VideoError(path_.string() + ": finishing the video failed: " + e.what());
  }
}

int VideoWriter::CountFrames(const std::filesystem::path& path) {
  cv::VideoCapture capture;
  try {
    if (!capture.open(path.string(), cv::CAP_FFMPEG)) {
      throw VideoError(path.string() + ": cannot open the video for reading");
    }
    int count = 0;
    cv::Mat frame;
    while (capture.read(frame)) ++count;
    return count;
  } catch (const cv::Exception& e) {
    throw VideoError(path.string() + ": reading the video failed: " + e.what());
  }
}

}  // namespace rsim::eval

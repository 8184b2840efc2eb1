#pragma once
// Encodes RGB frames with ffmpeg: raw rgb24 frames are piped to `ffmpeg -f rawvideo`, which
// writes a video file (H.264 for .mp4/.mkv/.mov, else what the extension implies) and/or
// numbered PNG frames (frame_00000.png, ...).

#include <sys/types.h>

#include <cstdint>
#include <string>
#include <vector>

namespace mixme {

struct VideoOutput {
  std::string video_path;  // "" = no video
  std::string frames_dir;  // "" = no PNG frames; created if missing
  int width = 640;
  int height = 480;
  double fps = 30.0;
  std::string ffmpeg = "ffmpeg";  // program name (PATH) or path
};

// The ffmpeg command line for `output` (argv, program first).
std::vector<std::string> ffmpeg_arguments(const VideoOutput& output);

class VideoEncoder {
 public:
  // Starts ffmpeg. Throws InputError if neither output is set or the size / fps is invalid,
  // std::runtime_error if ffmpeg cannot be started.
  explicit VideoEncoder(const VideoOutput& output);
  // Closes the pipe and waits for ffmpeg if finish() was not called (errors ignored).
  ~VideoEncoder();
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  // Appends one frame: width x height x 3 bytes, rows top to bottom. Throws
  // std::runtime_error if ffmpeg stopped reading.
  void add_frame(const std::uint8_t* rgb);
  int frames() const { return frames_; }
  // Ends the stream and waits for ffmpeg; throws std::runtime_error if it failed.
  void finish();

 private:
  VideoOutput output_;
  int pipe_fd_ = -1;
  pid_t pid_ = -1;
  int frames_ = 0;
};

}  // namespace mixme

#include "mixme/render/video_encoder.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "mixme/core/error.h"

extern char** environ;

namespace mixme {
namespace {

bool wants_h264(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  return ext == ".mp4" || ext == ".mkv" || ext == ".mov";
}

std::string format_fps(double fps) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", fps);
  return buffer;
}

}  // namespace

std::vector<std::string> ffmpeg_arguments(const VideoOutput& o) {
  std::vector<std::string> args = {o.ffmpeg,
                                   "-hide_banner",
                                   "-loglevel",
                                   "error",
                                   "-y",
                                   "-f",
                                   "rawvideo",
                                   "-pix_fmt",
                                   "rgb24",
                                   "-s",
                                   std::to_string(o.width) + "x" + std::to_string(o.height),
                                   "-framerate",
                                   format_fps(o.fps),
                                   "-i",
                                   "-"};
  if (!o.video_path.empty()) {
    if (wants_h264(o.video_path)) {
      // yuv420p (what players expect) needs even sizes: pad odd ones by a pixel.
      args.insert(args.end(), {"-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-preset",
                               "veryfast", "-crf", "20", "-pix_fmt", "yuv420p"});
    }
    args.push_back(o.video_path);
  }
  if (!o.frames_dir.empty()) {
    args.insert(args.end(), {"-f", "image2", "-start_number", "0",
                             (std::filesystem::path(o.frames_dir) / "frame_%05d.png").string()});
  }
  return args;
}

VideoEncoder::VideoEncoder(const VideoOutput& output) : output_(output) {
  if (output.video_path.empty() && output.frames_dir.empty()) {
    throw InputError(
        "nothing to write: give a video file (--out) and/or a frames folder "
        "(--frames-dir)");
  }
  if (output.width < 16 || output.height < 16 || output.width > 8192 || output.height > 8192) {
    throw InputError("image size " + std::to_string(output.width) + "x" +
                     std::to_string(output.height) + " outside 16..8192");
  }
  if (!(output.fps > 0.0) || !std::isfinite(output.fps)) {
    throw InputError("fps must be positive, got " + format_fps(output.fps));
  }
  if (!output.frames_dir.empty()) std::filesystem::create_directories(output.frames_dir);
  if (!output.video_path.empty()) {
    const auto parent = std::filesystem::path(output.video_path).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
  }

  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
  posix_spawn_file_actions_addclose(&actions, fds[0]);
  posix_spawn_file_actions_addclose(&actions, fds[1]);
  const std::vector<std::string> args = ffmpeg_arguments(output);
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const int spawned = posix_spawnp(&pid_, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[0]);
  if (spawned != 0) {
    close(fds[1]);
    throw std::runtime_error("cannot start " + output.ffmpeg + ": " + std::strerror(spawned) +
                             " (install ffmpeg)");
  }
  pipe_fd_ = fds[1];
  fcntl(pipe_fd_, F_SETFD, FD_CLOEXEC);
}

VideoEncoder::~VideoEncoder() {
  if (pipe_fd_ >= 0) close(pipe_fd_);
  if (pid_ > 0) {
    int status = 0;
    while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
  }
}

void VideoEncoder::add_frame(const std::uint8_t* rgb) {
  if (pipe_fd_ < 0) throw std::runtime_error("video encoder already finished");
  // A write to a pipe ffmpeg has closed must fail with EPIPE, not kill the process.
  struct sigaction ignore {
  }, previous{};
  ignore.sa_handler = SIG_IGN;
  sigaction(SIGPIPE, &ignore, &previous);
  std::size_t left = static_cast<std::size_t>(output_.width) * output_.height * 3;
  const std::uint8_t* p = rgb;
  while (left > 0) {
    const ssize_t n = write(pipe_fd_, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      sigaction(SIGPIPE, &previous, nullptr);
      throw std::runtime_error("ffmpeg stopped reading frames (see its message above)");
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  sigaction(SIGPIPE, &previous, nullptr);
  ++frames_;
}

void VideoEncoder::finish() {
  if (pipe_fd_ >= 0) {
    close(pipe_fd_);
    pipe_fd_ = -1;
  }
  if (pid_ <= 0) return;
  int status = 0;
  while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw std::runtime_error(
        "ffmpeg failed (exit status " +
        std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ") writing " +
        (output_.video_path.empty() ? output_.frames_dir : output_.video_path));
  }
}

}  // namespace mixme

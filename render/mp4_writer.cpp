// SPDX-License-Identifier: MIT
#include "render/mp4_writer.h"

#include "base/limits.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/mman.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <string_view>
#include <vector>

#include "base/output_file.h"

extern char** environ;

namespace xanim::render {
namespace {

constexpr std::string_view kInstall =
    "install Debian's ffmpeg package (apt-get install ffmpeg), which includes libx264";

// A file descriptor closed on destruction.
class Fd {
 public:
  Fd() = default;
  explicit Fd(int fd) : fd_(fd) {}
  Fd(Fd&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}
  Fd& operator=(Fd&& other) noexcept {
    if (this != &other) reset(std::exchange(other.fd_, -1));
    return *this;
  }
  ~Fd() { reset(); }
  int get() const { return fd_; }
  bool valid() const { return fd_ >= 0; }
  void reset(int fd = -1) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = fd;
  }

 private:
  int fd_ = -1;
};

// The program's path: `name` itself when it contains '/', else the first executable
// PATH/name. Empty when there is none.
std::string find_program(const std::string& name) {
  const auto executable = [](const std::string& p) {
    struct stat st {};
    return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(p.c_str(), X_OK) == 0;
  };
  if (name.find('/') != std::string::npos) return executable(name) ? name : std::string();
  const char* env = std::getenv("PATH");
  const std::string path = env ? env : "/usr/local/bin:/usr/bin:/bin";
  size_t start = 0;
  while (start <= path.size()) {
    const size_t end = std::min(path.find(':', start), path.size());
    const std::string dir = end > start ? path.substr(start, end - start) : std::string(".");
    const std::string candidate = dir + "/" + name;
    if (executable(candidate)) return candidate;
    start = end + 1;
  }
  return {};
}

// An anonymous in-memory file for a child's output: a file, not a pipe, so a child that
// writes much while we block on its stdin cannot deadlock against us.
Fd output_capture() {
  return Fd(::memfd_create("xanim-ffmpeg-output", MFD_CLOEXEC));
}

// The last `limit` bytes of a capture (the first ones with `from_start`), trimmed, its lines
// joined by "; ".
std::string read_capture(const Fd& fd, size_t limit = 1500, bool from_start = false) {
  struct stat st {};
  if (!fd.valid() || ::fstat(fd.get(), &st) != 0 || st.st_size <= 0) return {};
  const size_t size = from_start ? std::min(static_cast<size_t>(st.st_size), limit)
                                 : static_cast<size_t>(st.st_size);
  const size_t offset = !from_start && size > limit ? size - limit : 0;
  std::string text(size - offset, '\0');
  const ssize_t got = ::pread(fd.get(), text.data(), text.size(), static_cast<off_t>(offset));
  text.resize(got > 0 ? static_cast<size_t>(got) : 0);
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r' || text.back() == ' ')) {
    text.pop_back();
  }
  std::string joined;
  for (char c : text) {
    if (c == '\n') {
      joined += "; ";
    } else if (c != '\r') {
      joined += c;
    }
  }
  return joined;
}

struct Child {
  pid_t pid = -1;
};

// Starts `program` with `args`, stdin from `in` (or /dev/null when -1), stdout and stderr
// into the captures given (or /dev/null when -1). Every other descriptor is closed in the
// child so it holds no file of ours open.
Expected<Child> spawn(const std::string& program, const std::vector<std::string>& args, int in,
                      int out, int err) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  const auto route = [&](int fd, int target, int flags) {
    if (fd >= 0) {
      posix_spawn_file_actions_adddup2(&actions, fd, target);
    } else {
      posix_spawn_file_actions_addopen(&actions, target, "/dev/null", flags, 0);
    }
  };
  route(in, 0, O_RDONLY);
  route(out, 1, O_WRONLY);
  route(err, 2, O_WRONLY);
  posix_spawn_file_actions_addclosefrom_np(&actions, 3);
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(program.c_str()));
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  Child child;
  const int rc =
      ::posix_spawn(&child.pid, program.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return unexpected("cannot start " + program + ": " + std::strerror(rc));
  return child;
}

// Waits for `child`; returns its exit status, or 128 + signal, or -1 when it cannot be waited.
int wait_for(Child& child) {
  if (child.pid < 0) return -1;
  int status = 0;
  pid_t got;
  do {
    got = ::waitpid(child.pid, &status, 0);
  } while (got < 0 && errno == EINTR);
  child.pid = -1;
  if (got < 0) return -1;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

bool known_preset(const std::string& preset) {
  static const std::array<std::string_view, 9> kPresets = {"ultrafast", "superfast", "veryfast",
                                                           "faster",    "fast",      "medium",
                                                           "slow",      "slower",    "veryslow"};
  return std::find(kPresets.begin(), kPresets.end(), preset) != kPresets.end();
}

}  // namespace

struct Mp4Writer::Impl {
  std::string path;
  std::string temporary;
  int width = 0, height = 0;
  int encoded_width = 0, encoded_height = 0;
  int frames = 0;
  bool closed = false;
  bool failed = false;
  std::string program;
  Child child;
  Fd input;                     // our end of the encoder's stdin
  Fd errors;                    // the encoder's stderr
  std::vector<uint8_t> padded;  // scratch for odd sizes

  ~Impl() {
    if (child.pid > 0) {
      input.reset();
      ::kill(child.pid, SIGKILL);
      wait_for(child);
    }
    if (!closed && !temporary.empty()) remove_quietly(temporary);
  }

  // Stops the encoder (if running) and reports `what` with its last words.
  Expected<void> fail(const std::string& what) {
    failed = true;
    input.reset();
    std::string message = "cannot write \"" + path + "\": " + what;
    if (child.pid > 0) {
      const int status = wait_for(child);
      if (status != 0) message += " (ffmpeg exit status " + std::to_string(status) + ")";
    }
    const std::string said = read_capture(errors);
    if (!said.empty()) message += ": " + said;
    remove_quietly(temporary);
    return unexpected(message);
  }
};

Mp4Writer::Mp4Writer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Mp4Writer::Mp4Writer(Mp4Writer&&) noexcept = default;
Mp4Writer& Mp4Writer::operator=(Mp4Writer&&) noexcept = default;
Mp4Writer::~Mp4Writer() = default;

int Mp4Writer::frame_count() const {
  return impl_->frames;
}
int Mp4Writer::encoded_width() const {
  return impl_->encoded_width;
}
int Mp4Writer::encoded_height() const {
  return impl_->encoded_height;
}
const std::string& Mp4Writer::path() const {
  return impl_->path;
}

Expected<Mp4Writer> Mp4Writer::open(const std::string& path, int width, int height, FrameRate rate,
                                    const Mp4Options& options) {
  const auto bad = [&](const std::string& why) {
    return unexpected("cannot write \"" + path + "\": " + why);
  };
  if (width < 1 || width > kMaxImageSide || height < 1 || height > kMaxImageSide) {
    return bad("MP4 size " + std::to_string(width) + "x" + std::to_string(height) +
               " is outside [1, " + std::to_string(kMaxImageSide) + "] per side");
  }
  if (auto valid = validate(rate); !valid) return bad(valid.error().message);
  if (options.crf < 0 || options.crf > 51) {
    return bad("crf " + std::to_string(options.crf) + " is outside [0, 51]");
  }
  if (!known_preset(options.preset)) {
    return bad("\"" + options.preset + "\" is no x264 preset (ultrafast ... veryslow)");
  }
  if (options.threads < 0 || options.threads > 64) {
    return bad("threads " + std::to_string(options.threads) + " is outside [0, 64]");
  }
  auto temporary = temporary_path_for(path);
  if (!temporary) return unexpected(temporary.error());

  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->width = width;
  impl->height = height;
  impl->encoded_width = width + (width & 1);
  impl->encoded_height = height + (height & 1);
  impl->program = find_program(options.ffmpeg);
  if (impl->program.empty()) {
    return bad("the encoder program \"" + options.ffmpeg + "\" was not found" +
               (options.ffmpeg.find('/') == std::string::npos ? " on PATH" : "") + "; " +
               std::string(kInstall));
  }
  // The encoder's absence shows only after the first frame was read, so ask first: a render
  // should stop before its first frame, not after its last.
  {
    Fd out = output_capture();
    if (!out.valid()) return bad(std::string("memfd_create: ") + std::strerror(errno));
    auto probe =
        spawn(impl->program, {"-hide_banner", "-loglevel", "error", "-h", "encoder=libx264"}, -1,
              out.get(), out.get());
    if (!probe) return bad(probe.error().message);
    const int status = wait_for(*probe);
    const std::string said = read_capture(out, 400, true);
    if (status != 0) {
      return bad(impl->program + " -h failed (exit status " + std::to_string(status) +
                 (said.empty() ? "" : ": " + said) + "); " + std::string(kInstall));
    }
    if (said.find("Encoder libx264") == std::string::npos) {
      return bad(impl->program + " has no libx264 H.264 encoder; " + std::string(kInstall));
    }
  }

  int pair[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, pair) != 0) {
    return bad(std::string("socketpair: ") + std::strerror(errno));
  }
  impl->input.reset(pair[0]);
  Fd child_input(pair[1]);
  impl->errors = output_capture();
  if (!impl->errors.valid()) return bad(std::string("memfd_create: ") + std::strerror(errno));
  const std::string size =
      std::to_string(impl->encoded_width) + "x" + std::to_string(impl->encoded_height);
  std::vector<std::string> args = {
      "-hide_banner", "-nostdin", "-loglevel", "error", "-nostats",
      // Input: raw 8-bit sRGB frames at the exact rational rate, timestamps k * den / num.
      "-f", "rawvideo", "-pix_fmt", "rgb24", "-video_size", size, "-framerate", rate.to_string(),
      "-i", "pipe:0", "-an",
      // BT.709 limited range is what browsers assume for untagged HD; tag it as well, with
      // accurate rounding and full chroma interpolation for the 4:2:0 step.
      "-vf",
      "scale=out_color_matrix=bt709:out_range=tv:flags=accurate_rnd+full_chroma_int,"
      "format=yuv420p",
      "-c:v", "libx264", "-preset", options.preset, "-crf", std::to_string(options.crf), "-pix_fmt",
      "yuv420p", "-colorspace", "bt709", "-color_primaries", "bt709", "-color_trc", "bt709",
      "-color_range", "tv"};
  if (options.threads > 0) {
    args.insert(args.end(), {"-threads", std::to_string(options.threads)});
  }
  args.insert(args.end(), {"-movflags", "+faststart", "-f", "mp4", "-y", *temporary});
  impl->temporary = *temporary;
  auto child = spawn(impl->program, args, child_input.get(), -1, impl->errors.get());
  if (!child) return bad(child.error().message);
  impl->child = *child;
  return Mp4Writer(std::move(impl));
}

Expected<void> Mp4Writer::append(const Rgb8Image& frame) {
  if (!impl_ || impl_->closed) return unexpected("MP4: append after close");
  Impl& m = *impl_;
  const std::string where = "frame " + std::to_string(m.frames);
  if (m.failed)
    return unexpected("cannot write \"" + m.path + "\": " + where + ": an earlier frame failed");
  if (frame.width != m.width || frame.height != m.height) {
    return unexpected("cannot write \"" + m.path + "\": " + where + " is " +
                      std::to_string(frame.width) + "x" + std::to_string(frame.height) +
                      ", the movie is " + std::to_string(m.width) + "x" + std::to_string(m.height));
  }
  const size_t row = 3 * static_cast<size_t>(m.width);
  if (frame.rgb.size() != row * static_cast<size_t>(m.height)) {
    return unexpected("cannot write \"" + m.path + "\": " + where + " holds " +
                      std::to_string(frame.rgb.size()) + " bytes, not 3 * " +
                      std::to_string(m.width) + " * " + std::to_string(m.height));
  }
  const uint8_t* data = frame.rgb.data();
  size_t size = frame.rgb.size();
  if (m.encoded_width != m.width || m.encoded_height != m.height) {
    // Pad by repeating the last column and row (see the header).
    const size_t out_row = 3 * static_cast<size_t>(m.encoded_width);
    m.padded.resize(out_row * static_cast<size_t>(m.encoded_height));
    for (int y = 0; y < m.encoded_height; ++y) {
      const uint8_t* src = frame.rgb.data() + row * static_cast<size_t>(std::min(y, m.height - 1));
      uint8_t* dst = m.padded.data() + out_row * static_cast<size_t>(y);
      std::memcpy(dst, src, row);
      if (m.encoded_width != m.width) std::memcpy(dst + row, src + row - 3, 3);
    }
    data = m.padded.data();
    size = m.padded.size();
  }
  // send() with MSG_NOSIGNAL: an encoder that died gives EPIPE here instead of a SIGPIPE that
  // would kill the whole render.
  while (size > 0) {
    const ssize_t sent = ::send(m.input.get(), data, size, MSG_NOSIGNAL);
    if (sent < 0) {
      if (errno == EINTR) continue;
      return m.fail(where + ": the encoder stopped reading (" + std::strerror(errno) + ")");
    }
    data += sent;
    size -= static_cast<size_t>(sent);
  }
  ++m.frames;
  return ok();
}

Expected<void> Mp4Writer::close() {
  if (!impl_ || impl_->closed) return unexpected("MP4: closed twice");
  Impl& m = *impl_;
  if (m.failed) return unexpected("cannot write \"" + m.path + "\": an earlier frame failed");
  if (m.frames == 0) {
    // An encoder given no frame would write a movie without a picture; write nothing.
    m.failed = true;
    m.input.reset();
    ::kill(m.child.pid, SIGKILL);
    wait_for(m.child);
    remove_quietly(m.temporary);
    return unexpected("cannot write \"" + m.path + "\": no frames");
  }
  m.input.reset();  // end of stream: the encoder flushes, then rewrites for +faststart
  const int status = wait_for(m.child);
  if (status != 0) {
    return m.fail("the encoder failed (ffmpeg exit status " + std::to_string(status) + ")");
  }
  struct stat st {};
  if (::stat(m.temporary.c_str(), &st) != 0 || st.st_size == 0) {
    return m.fail("the encoder wrote no file");
  }
  m.closed = true;
  return rename_into_place(m.temporary, m.path);
}

}  // namespace xanim::render

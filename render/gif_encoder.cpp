// SPDX-License-Identifier: MIT
#include "render/gif_encoder.h"

#include "base/limits.h"

#include <fcntl.h>
#include <gif_lib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <numeric>
#include <vector>

#include "base/output_file.h"

namespace xanim::render {
namespace {

// Browsers show a GIF delay of 0 or 1 cs as 10 cs.
constexpr int64_t kMinDelayCs = 2;
constexpr int64_t kMaxDelayCs = 65535;
// A frame whose changed pixels the global table maps with a mean squared error above this
// (per channel, in 8-bit codes squared: an RMS error of 3 codes) gets a local table.
constexpr double kAutoLocalMse = 9.0;

using Colour = std::array<uint8_t, 3>;

uint32_t pack(const uint8_t* p) {
  return (uint32_t{p[0]} << 16) | (uint32_t{p[1]} << 8) | uint32_t{p[2]};
}
Colour unpack(uint32_t key) {
  return {static_cast<uint8_t>(key >> 16), static_cast<uint8_t>(key >> 8),
          static_cast<uint8_t>(key)};
}

int distance2(const Colour& a, const Colour& b) {
  const int dr = a[0] - b[0], dg = a[1] - b[1], db = a[2] - b[2];
  return dr * dr + dg * dg + db * db;
}

// A colour table with a cache from exact colours to their nearest entry. The cache is an
// open-addressing hash of the 24-bit colours seen, because a rendered frame has tens of
// thousands of distinct colours and each would otherwise search all 255 entries every frame.
class Palette {
 public:
  explicit Palette(std::vector<Colour> colours) : colours_(std::move(colours)) {
    // One slot past the colours is the transparent index; GIF tables come in powers of two.
    table_size_ = 2;
    while (table_size_ < static_cast<int>(colours_.size()) + 1) table_size_ *= 2;
    clear_cache(1 << 12);
  }

  int transparent_index() const { return static_cast<int>(colours_.size()); }
  int table_size() const { return table_size_; }
  const std::vector<Colour>& colours() const { return colours_; }

  uint8_t nearest(uint32_t key) {
    size_t slot = hash(key);
    while (true) {
      if (keys_[slot] == kEmpty) break;
      if (keys_[slot] == key) return values_[slot];
      slot = (slot + 1) & mask_;
    }
    const Colour c = unpack(key);
    int best = 0, best_d = distance2(c, colours_[0]);
    for (int i = 1; i < static_cast<int>(colours_.size()) && best_d > 0; ++i) {
      const int d = distance2(c, colours_[i]);
      if (d < best_d) best = i, best_d = d;
    }
    keys_[slot] = key;
    values_[slot] = static_cast<uint8_t>(best);
    // Grow at half load; a cache of more than 2^19 colours (5 MB) starts afresh, which bounds
    // the memory of long noisy sequences at the cost of some repeated searches.
    if (++used_ * 2 > keys_.size()) {
      if (keys_.size() >= (size_t{1} << 20)) {
        clear_cache(keys_.size());
      } else {
        rehash(keys_.size() * 2);
      }
    }
    return static_cast<uint8_t>(best);
  }

  ColorMapObject* make_map() const {
    std::vector<GifColorType> entries(static_cast<size_t>(table_size_), GifColorType{0, 0, 0});
    for (size_t i = 0; i < colours_.size(); ++i) {
      entries[i] = GifColorType{colours_[i][0], colours_[i][1], colours_[i][2]};
    }
    return GifMakeMapObject(table_size_, entries.data());
  }

 private:
  static constexpr uint32_t kEmpty = 0xffffffffu;
  size_t hash(uint32_t key) const { return (key * 2654435761u) & mask_; }
  void clear_cache(size_t capacity) {
    keys_.assign(capacity, kEmpty);
    values_.assign(capacity, 0);
    mask_ = capacity - 1;
    used_ = 0;
  }
  void rehash(size_t capacity) {
    std::vector<uint32_t> old_keys = std::move(keys_);
    std::vector<uint8_t> old_values = std::move(values_);
    clear_cache(capacity);
    for (size_t i = 0; i < old_keys.size(); ++i) {
      if (old_keys[i] == kEmpty) continue;
      size_t slot = hash(old_keys[i]);
      while (keys_[slot] != kEmpty) slot = (slot + 1) & mask_;
      keys_[slot] = old_keys[i];
      values_[slot] = old_values[i];
      ++used_;
    }
  }

  std::vector<Colour> colours_;
  int table_size_ = 2;
  std::vector<uint32_t> keys_;
  std::vector<uint8_t> values_;
  size_t mask_ = 0;
  size_t used_ = 0;
};

struct WeightedColour {
  uint32_t key;
  uint32_t count;
};

// Distinct colours of `keys` with their counts (sorted by key, so deterministic).
std::vector<WeightedColour> histogram(std::vector<uint32_t> keys) {
  std::sort(keys.begin(), keys.end());
  std::vector<WeightedColour> out;
  for (size_t i = 0; i < keys.size();) {
    size_t j = i + 1;
    while (j < keys.size() && keys[j] == keys[i]) ++j;
    out.push_back({keys[i], static_cast<uint32_t>(j - i)});
    i = j;
  }
  return out;
}

// Median cut: repeatedly splits the box with the largest squared error at the weighted median
// of its widest-spread channel, then represents each box by its weighted mean. Gives the
// frame's own colours when there are at most `max_colours`.
std::vector<Colour> median_cut(std::vector<WeightedColour> colours, size_t max_colours) {
  std::vector<Colour> out;
  if (colours.size() <= max_colours) {
    for (const WeightedColour& c : colours) out.push_back(unpack(c.key));
    return out;
  }
  struct Box {
    size_t begin, end;
    double error;  // sum of count * squared distance to the mean
    int axis;      // channel of largest variance
    Colour mean;
  };
  const auto channel = [](uint32_t key, int axis) { return (key >> (16 - 8 * axis)) & 0xffu; };
  const auto measure = [&](size_t begin, size_t end) {
    double n = 0, sum[3] = {0, 0, 0}, sum2[3] = {0, 0, 0};
    for (size_t i = begin; i < end; ++i) {
      const double w = colours[i].count;
      n += w;
      for (int a = 0; a < 3; ++a) {
        const double v = channel(colours[i].key, a);
        sum[a] += w * v;
        sum2[a] += w * v * v;
      }
    }
    Box box{begin, end, 0.0, 0, {}};
    double best_var = -1.0;
    for (int a = 0; a < 3; ++a) {
      const double var = sum2[a] - sum[a] * sum[a] / n;  // n * variance
      box.error += var;
      if (var > best_var) best_var = var, box.axis = a;
      box.mean[a] = static_cast<uint8_t>(std::clamp(sum[a] / n + 0.5, 0.0, 255.0));
    }
    if (end - begin < 2) box.error = 0.0;
    return box;
  };
  std::vector<Box> boxes{measure(0, colours.size())};
  while (boxes.size() < max_colours) {
    const auto worst = std::max_element(
        boxes.begin(), boxes.end(), [](const Box& a, const Box& b) { return a.error < b.error; });
    if (worst->error <= 0.0) break;
    const Box box = *worst;
    const int axis = box.axis;
    std::sort(colours.begin() + static_cast<std::ptrdiff_t>(box.begin),
              colours.begin() + static_cast<std::ptrdiff_t>(box.end),
              [&](const WeightedColour& a, const WeightedColour& b) {
                const uint32_t ca = channel(a.key, axis), cb = channel(b.key, axis);
                return ca != cb ? ca < cb : a.key < b.key;
              });
    uint64_t total = 0;
    for (size_t i = box.begin; i < box.end; ++i) total += colours[i].count;
    uint64_t running = 0;
    size_t split = box.begin + 1;
    for (size_t i = box.begin; i < box.end - 1; ++i) {
      running += colours[i].count;
      split = i + 1;
      if (2 * running >= total) break;
    }
    *worst = measure(box.begin, split);
    boxes.push_back(measure(split, box.end));
  }
  for (const Box& b : boxes) out.push_back(b.mean);
  // Equal means can come out of different boxes; a table needs each colour once.
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::string gif_error(int code) {
  const char* text = GifErrorString(code);
  return text ? std::string(text) : "giflib error " + std::to_string(code);
}

}  // namespace

struct GifEncoder::Impl {
  std::string path;
  std::string temporary;
  int width = 0, height = 0;
  FrameRate rate;
  GifOptions options;
  GifFileType* gif = nullptr;
  bool closed = false;
  bool failed = false;
  GifStats stats;

  // The frame waiting for its delay, and the index it was appended as.
  Rgb8Image pending;
  bool has_pending = false;
  int64_t pending_index = 0;
  // Per pixel, the colour it was last encoded from (what change detection compares with).
  std::vector<uint8_t> reference;
  // What a player shows now, for the error statistics.
  std::vector<uint8_t> shown;
  double error_sum = 0.0;
  std::unique_ptr<Palette> global;
  // Scratch, kept to avoid reallocating per frame.
  std::vector<uint8_t> changed;
  std::vector<GifPixelType> line;

  ~Impl() {
    if (gif) {
      int error = 0;
      EGifCloseFile(gif, &error);
    }
    if (!closed && !temporary.empty()) remove_quietly(temporary);
  }

  // Abandons the file (closed and removed now, not at destruction) and reports `what`.
  Expected<void> fail(const std::string& what) {
    failed = true;
    if (gif) {
      int error = 0;
      EGifCloseFile(gif, &error);
      gif = nullptr;
    }
    if (!temporary.empty()) remove_quietly(temporary);
    return unexpected("cannot write \"" + path + "\": " + what);
  }
  Expected<void> fail_gif(const std::string& what) {
    const std::string cause = gif_error(gif ? gif->Error : 0);
    return fail(what + ": " + cause);
  }

  int64_t start_cs(int64_t index) const { return rate.frame_start_ticks(index, 100); }

  Expected<void> write_header(const Palette& palette) {
    ColorMapObject* map = palette.make_map();
    if (!map) return fail("cannot make a colour table");
    EGifSetGifVersion(gif, true);
    const int status = EGifPutScreenDesc(gif, width, height, 8, 0, map);
    GifFreeMapObject(map);
    if (status != GIF_OK) return fail_gif("screen descriptor");
    if (options.loop_count >= 0) {
      // NETSCAPE2.0 sub-block 1: the loop count, little-endian.
      const GifByteType loop[3] = {1, static_cast<GifByteType>(options.loop_count & 0xff),
                                   static_cast<GifByteType>((options.loop_count >> 8) & 0xff)};
      if (EGifPutExtensionLeader(gif, APPLICATION_EXT_FUNC_CODE) != GIF_OK ||
          EGifPutExtensionBlock(gif, 11, "NETSCAPE2.0") != GIF_OK ||
          EGifPutExtensionBlock(gif, 3, loop) != GIF_OK || EGifPutExtensionTrailer(gif) != GIF_OK) {
        return fail_gif("loop extension");
      }
    }
    return ok();
  }

  Expected<void> write_control(int64_t delay_cs, int transparent) {
    GraphicsControlBlock gcb;
    gcb.DisposalMode = DISPOSE_DO_NOT;
    gcb.UserInputFlag = false;
    gcb.DelayTime = static_cast<int>(delay_cs);
    gcb.TransparentColor = transparent;
    GifByteType extension[4];
    EGifGCBToExtension(&gcb, extension);
    if (EGifPutExtension(gif, GRAPHICS_EXT_FUNC_CODE, 4, extension) != GIF_OK) {
      return fail_gif("graphic control extension");
    }
    stats.delay_sum_cs += delay_cs;
    return ok();
  }

  // Writes `frame` shown for `delay_cs`.
  Expected<void> write_frame(const Rgb8Image& frame, int64_t delay_cs) {
    const uint8_t* src = frame.rgb.data();
    const size_t n = static_cast<size_t>(width) * static_cast<size_t>(height);
    if (!global) {
      std::vector<uint32_t> keys(n);
      for (size_t i = 0; i < n; ++i) keys[i] = pack(src + 3 * i);
      global = std::make_unique<Palette>(median_cut(histogram(std::move(keys)), 255));
      if (auto s = write_header(*global); !s) return s;
      // The first frame covers the screen; no pixel is transparent.
      if (auto s = write_control(delay_cs, NO_TRANSPARENT_COLOR); !s) return s;
      if (EGifPutImageDesc(gif, 0, 0, width, height, false, nullptr) != GIF_OK) {
        return fail_gif("image descriptor");
      }
      line.resize(static_cast<size_t>(width));
      for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
          line[x] = global->nearest(pack(src + 3 * (static_cast<size_t>(y) * width + x)));
        }
        if (EGifPutLine(gif, line.data(), width) != GIF_OK) return fail_gif("image data");
      }
      reference = frame.rgb;
      shown.resize(3 * n);
      for (size_t i = 0; i < n; ++i) {
        const Colour& c = global->colours()[global->nearest(pack(src + 3 * i))];
        std::memcpy(shown.data() + 3 * i, c.data(), 3);
      }
      account(frame);
      return ok();
    }

    // The rectangle of pixels that moved away from what they were last encoded from.
    const int tolerance = options.change_tolerance;
    changed.assign(n, 0);
    int x0 = width, y0 = height, x1 = -1, y1 = -1;
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        const size_t i = static_cast<size_t>(y) * width + x;
        const uint8_t* s = src + 3 * i;
        const uint8_t* r = reference.data() + 3 * i;
        if (std::abs(s[0] - r[0]) > tolerance || std::abs(s[1] - r[1]) > tolerance ||
            std::abs(s[2] - r[2]) > tolerance) {
          changed[i] = 1;
          x0 = std::min(x0, x), x1 = std::max(x1, x);
          y0 = std::min(y0, y), y1 = std::max(y1, y);
        }
      }
    }
    if (x1 < 0) {
      // Nothing changed: a 1x1 transparent frame carries the delay, so every appended frame
      // stays one GIF frame (players and tools count frames) for ~20 bytes.
      if (auto s = write_control(delay_cs, global->transparent_index()); !s) return s;
      if (EGifPutImageDesc(gif, 0, 0, 1, 1, false, nullptr) != GIF_OK) {
        return fail_gif("image descriptor");
      }
      GifPixelType index = static_cast<GifPixelType>(global->transparent_index());
      if (EGifPutLine(gif, &index, 1) != GIF_OK) return fail_gif("image data");
      account(frame);
      return ok();
    }
    const int rect_w = x1 - x0 + 1, rect_h = y1 - y0 + 1;

    Palette* palette = global.get();
    std::unique_ptr<Palette> local;
    if (options.palette != GifPalette::global) {
      bool want_local = options.palette == GifPalette::per_frame;
      std::vector<uint32_t> keys;
      for (int y = y0; y <= y1; ++y) {
        for (int x = x0; x <= x1; ++x) {
          const size_t i = static_cast<size_t>(y) * width + x;
          if (changed[i]) keys.push_back(pack(src + 3 * i));
        }
      }
      if (!want_local) {
        // A local table costs its 3 * 256 bytes in every frame that has one, so only where
        // the global table is poor (RMS over 3 codes) and a local one at least halves the error.
        double global_error = 0.0;
        for (uint32_t key : keys) {
          global_error += distance2(unpack(key), global->colours()[global->nearest(key)]);
        }
        const double count = 3.0 * static_cast<double>(keys.size());
        if (global_error > kAutoLocalMse * count) {
          local = std::make_unique<Palette>(median_cut(histogram(keys), 255));
          double local_error = 0.0;
          for (uint32_t key : keys) {
            local_error += distance2(unpack(key), local->colours()[local->nearest(key)]);
          }
          if (2.0 * local_error > global_error) local.reset();
        }
      }
      if (want_local)
        local = std::make_unique<Palette>(median_cut(histogram(std::move(keys)), 255));
      if (local) {
        palette = local.get();
        ++stats.local_palettes;
      }
    }
    if (auto s = write_control(delay_cs, palette->transparent_index()); !s) return s;
    ColorMapObject* map = local ? local->make_map() : nullptr;
    if (local && !map) return fail("cannot make a colour table");
    const int desc = EGifPutImageDesc(gif, x0, y0, rect_w, rect_h, false, map);
    if (map) GifFreeMapObject(map);
    if (desc != GIF_OK) return fail_gif("image descriptor");
    const auto transparent = static_cast<GifPixelType>(palette->transparent_index());
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const size_t i = static_cast<size_t>(y) * width + x;
        if (changed[i]) {
          line[x - x0] = palette->nearest(pack(src + 3 * i));
          std::memcpy(reference.data() + 3 * i, src + 3 * i, 3);
          std::memcpy(shown.data() + 3 * i, palette->colours()[line[x - x0]].data(), 3);
        } else {
          line[x - x0] = transparent;
        }
      }
      if (EGifPutLine(gif, line.data(), rect_w) != GIF_OK) return fail_gif("image data");
    }
    account(frame);
    return ok();
  }

  // Counts a written frame and its error against what is shown now.
  void account(const Rgb8Image& frame) {
    ++stats.frames_written;
    int64_t sum = 0;
    for (size_t i = 0; i < shown.size(); ++i) sum += std::abs(int{shown[i]} - int{frame.rgb[i]});
    const double frame_error = static_cast<double>(sum) / static_cast<double>(shown.size());
    error_sum += frame_error;
    stats.mean_abs_error = error_sum / stats.frames_written;
    stats.worst_frame_error = std::max(stats.worst_frame_error, frame_error);
  }
};

GifEncoder::GifEncoder(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
GifEncoder::GifEncoder(GifEncoder&&) noexcept = default;
GifEncoder& GifEncoder::operator=(GifEncoder&&) noexcept = default;
GifEncoder::~GifEncoder() = default;

const GifStats& GifEncoder::stats() const {
  return impl_->stats;
}
const std::string& GifEncoder::path() const {
  return impl_->path;
}

Expected<GifEncoder> GifEncoder::open(const std::string& path, int width, int height,
                                      FrameRate rate, const GifOptions& options) {
  const auto bad = [&](const std::string& why) {
    return unexpected("cannot write \"" + path + "\": " + why);
  };
  if (width < 1 || width > kMaxImageSide || height < 1 || height > kMaxImageSide) {
    return bad("GIF size " + std::to_string(width) + "x" + std::to_string(height) +
               " is outside [1, " + std::to_string(kMaxImageSide) + "] per side");
  }
  if (auto valid = validate(rate); !valid) return bad(valid.error().message);
  // The longest frame at the lowest rate must fit GIF's 16-bit delay.
  if (rate.frame_start_ticks(1, 100) > kMaxDelayCs) {
    return bad("frame rate " + rate.to_string() + " gives frames longer than GIF's 655.35 s");
  }
  if (options.loop_count < -1 || options.loop_count > 65535) {
    return bad("loop count " + std::to_string(options.loop_count) + " is outside [-1, 65535]");
  }
  if (options.change_tolerance < 0 || options.change_tolerance > 255) {
    return bad("change tolerance " + std::to_string(options.change_tolerance) +
               " is outside [0, 255]");
  }
  auto temporary = temporary_path_for(path);
  if (!temporary) return unexpected(temporary.error());
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->width = width;
  impl->height = height;
  impl->rate = rate;
  impl->options = options;
  // Opened here with O_CLOEXEC (giflib's own open does not set it), so a movie encoder process
  // started later does not inherit the descriptor.
  const int fd = ::open(temporary->c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) return bad(std::strerror(errno));
  impl->temporary = *temporary;
  int error = 0;
  impl->gif = EGifOpenFileHandle(fd, &error);
  if (!impl->gif) {
    ::close(fd);
    return bad(gif_error(error));
  }
  return GifEncoder(std::move(impl));
}

Expected<void> GifEncoder::append(const Rgb8Image& frame) {
  if (!impl_ || impl_->closed) return unexpected("GIF: append after close");
  Impl& g = *impl_;
  const std::string where = "frame " + std::to_string(g.stats.frames_appended);
  if (g.failed) return g.fail(where + ": an earlier frame failed");
  if (frame.width != g.width || frame.height != g.height) {
    return unexpected("cannot write \"" + g.path + "\": " + where + " is " +
                      std::to_string(frame.width) + "x" + std::to_string(frame.height) +
                      ", the GIF is " + std::to_string(g.width) + "x" + std::to_string(g.height));
  }
  if (frame.rgb.size() != 3 * static_cast<size_t>(g.width) * static_cast<size_t>(g.height)) {
    return unexpected("cannot write \"" + g.path + "\": " + where + " holds " +
                      std::to_string(frame.rgb.size()) + " bytes, not 3 * " +
                      std::to_string(g.width) + " * " + std::to_string(g.height));
  }
  const int64_t index = g.stats.frames_appended++;
  if (!g.has_pending) {
    g.pending = frame;
    g.pending_index = index;
    g.has_pending = true;
    return ok();
  }
  const int64_t delay = g.start_cs(index) - g.start_cs(g.pending_index);
  if (delay < kMinDelayCs) {
    ++g.stats.frames_dropped;
    return ok();
  }
  if (auto s = g.write_frame(g.pending, delay); !s) return s;
  g.pending = frame;
  g.pending_index = index;
  return ok();
}

Expected<void> GifEncoder::close() {
  if (!impl_ || impl_->closed) return unexpected("GIF: closed twice");
  Impl& g = *impl_;
  if (g.failed) return g.fail("an earlier frame failed");
  if (!g.has_pending) return g.fail("no frames");
  const int64_t delay =
      std::max(kMinDelayCs, g.start_cs(g.stats.frames_appended) - g.start_cs(g.pending_index));
  if (auto s = g.write_frame(g.pending, delay); !s) return s;
  g.pending = Rgb8Image();
  int error = 0;
  const int status = EGifCloseFile(g.gif, &error);  // frees g.gif whatever the outcome
  g.gif = nullptr;
  if (status != GIF_OK) return g.fail(gif_error(error));
  struct stat st {};
  if (::stat(g.temporary.c_str(), &st) == 0) g.stats.bytes = st.st_size;
  g.closed = true;
  return rename_into_place(g.temporary, g.path);
}

}  // namespace xanim::render

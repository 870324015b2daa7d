// SPDX-License-Identifier: MIT
#include "scenes/check/frame_check.h"

#include "base/number_text.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <system_error>

namespace xanim::scenes::check {
namespace {

namespace fs = std::filesystem;

std::string frame_digits(long frame) {
  char buf[32];
  // Zero-padded to four digits, so JUnit case names and PNG names sort in frame order.
  std::snprintf(buf, sizeof buf, "%04ld", frame);
  return buf;
}

// A file-name-safe version of the case name.
std::string file_stem(const std::string& name) {
  std::string s;
  for (char c : name) {
    const bool safe = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '-' || c == '_' || c == '.';
    s += safe ? c : '_';
  }
  // The case name comes from the user: a slash in it must not put a picture outside the report's
  // png/ folder, nor an empty one make a hidden file.
  return s.empty() ? "check" : s;
}

// `image` shrunk by the smallest whole factor that makes it at most `max_width` wide: each
// pixel the mean of its block's finite values (premultiplied colour averages correctly), or the
// block's first value when none is finite (a Z background stays infinite).
render::ChannelImage shrink(const render::ChannelImage& image, int max_width) {
  if (image.width <= max_width) return image;
  const int factor = (image.width + max_width - 1) / max_width;
  render::ChannelImage out;
  out.width = (image.width + factor - 1) / factor;
  out.height = (image.height + factor - 1) / factor;
  out.channels = image.channels;
  const std::size_t n = image.channels.size();
  out.values.resize(static_cast<std::size_t>(out.width) * out.height * n);
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      for (std::size_t c = 0; c < n; ++c) {
        double sum = 0.0;
        int count = 0;
        for (int by = y * factor; by < std::min(image.height, (y + 1) * factor); ++by) {
          for (int bx = x * factor; bx < std::min(image.width, (x + 1) * factor); ++bx) {
            const float v = image.at(bx, by, c);
            // Non-finite values are left out of the mean: one NaN or infinity would otherwise
            // make the whole block's pixel non-finite.
            if (std::isfinite(v)) sum += v, ++count;
          }
        }
        out.values[(static_cast<std::size_t>(y) * out.width + x) * n + c] =
            count ? static_cast<float>(sum / count) : image.at(x * factor, y * factor, c);
      }
    }
  }
  return out;
}

std::string picture_stem(const FrameCheckSettings& settings, long frame) {
  return "png/" + file_stem(settings.case_name) + "." + frame_digits(frame);
}

// Writes the thumbnail of `image` to the report's png/ folder; its path relative to the
// report, or "" (with a note) when it cannot be written.
std::string write_thumbnail(const render::ChannelImage& image, const FrameCheckSettings& settings,
                            long frame, std::vector<std::string>& notes) {
  const std::string name = picture_stem(settings, frame) + ".thumb.png";
  const fs::path path = settings.report_dir / name;
  std::error_code ec;
  fs::create_directories(path.parent_path(), ec);
  if (auto written = render::write_display_png(path.string(), shrink(image, kThumbnailWidth));
      !written) {
    notes.push_back(written.error().message);
    return "";
  }
  return name;
}

}  // namespace

std::string describe(const render::CompareThresholds& t) {
  std::string s = "fail " + format_g(t.fail);
  if (t.fail_relative > 0) s += ", fail-relative " + format_g(t.fail_relative);
  s += ", fail-percent " + format_g(t.fail_percent) + " %";
  if (std::isfinite(t.hard_fail)) s += ", hard-fail " + format_g(t.hard_fail);
  if (t.allow_failures > 0) s += ", allow-failures " + std::to_string(t.allow_failures);
  s += ", warn " + format_g(t.warn);
  if (t.warn_relative > 0) s += ", warn-relative " + format_g(t.warn_relative);
  s += ", warn-percent " + format_g(t.warn_percent) + " %";
  if (std::isfinite(t.hard_warn)) s += ", hard-warn " + format_g(t.hard_warn);
  return s;
}

FrameCheck check_frame(const FrameFiles& files, const FrameCheckSettings& settings,
                       const std::vector<std::string>& state_differences) {
  const auto start = std::chrono::steady_clock::now();
  FrameCheck out;
  ReportRow& row = out.row;
  row.case_name = settings.case_name;
  row.frame = files.frame;
  row.time_s = files.time_s;
  row.thresholds = describe(settings.thresholds);
  JunitCase& junit = out.junit;
  junit.name = "frame " + frame_digits(files.frame);
  junit.class_name = "xanim.check." + settings.case_name;

  std::error_code ec;
  std::optional<render::ChannelImage> fresh, ref;
  // Outcome is ordered worst first (report.h), and every finding lowers the row with min(): the row
  // shows the worst thing wrong with the frame, however many are, and the notes keep all of them.
  // Both files are always loaded, so a frame missing its output and its reference says both.
  auto load = [&](const std::string& path, Outcome missing,
                  std::optional<render::ChannelImage>& image) {
    if (!fs::is_regular_file(path, ec)) {
      row.outcome = std::min(row.outcome, missing);
      row.notes.push_back(path + " is missing");
      return;
    }
    auto read = render::read_channels(path, settings.channels);
    if (!read) {
      row.outcome = std::min(row.outcome, Outcome::unreadable);
      row.notes.push_back(read.error().message);
      return;
    }
    image = std::move(*read);
  };
  load(files.fresh, Outcome::no_output, fresh);
  load(files.ref, Outcome::no_reference, ref);

  const std::string stem = picture_stem(settings, files.frame);
  auto picture = [&](const std::string& name, auto&& write) {
    const fs::path path = settings.report_dir / (stem + "." + name + ".png");
    fs::create_directories(path.parent_path(), ec);
    if (auto written = write(path.string()); !written) {
      row.notes.push_back(written.error().message);
      return std::string();
    }
    return stem + "." + name + ".png";
  };

  if (fresh && ref) {
    if (auto comparable = render::check_comparable(*fresh, files.fresh, *ref, files.ref);
        !comparable) {
      // Images of different sizes or channels have no per-pixel error: the comparison is not made
      // and the frame cannot pass, whatever the thresholds.
      row.outcome = Outcome::mismatch;
      row.notes.push_back(comparable.error().message);
    } else {
      const render::CompareResult r = render::compare_images(*fresh, *ref, settings.thresholds);
      row.compared = true;
      row.max_error = r.max_error;
      row.max_x = r.max_x;
      row.max_y = r.max_y;
      row.max_channel = fresh->channels.empty() ? "" : fresh->channels[r.max_channel];
      row.failed_percent = r.failed_percent;
      row.nonfinite_mismatches = r.nonfinite_mismatches;
      // Plain assignment is safe here: both images loaded and matched, so nothing has lowered the
      // row yet.
      if (r.verdict == render::CompareVerdict::fail) row.outcome = Outcome::failed;
      if (r.verdict == render::CompareVerdict::warn) row.outcome = Outcome::warned;
      if (r.max_error > 0) {
        char buf[200];
        std::snprintf(buf, sizeof buf,
                      "max error %.6g at (%d, %d) in %s: %.6g here, %.6g in the "
                      "reference",
                      r.max_error, r.max_x, r.max_y, row.max_channel.c_str(), r.max_fresh,
                      r.max_ref);
        row.notes.push_back(buf);
      }
    }
  }
  // The controller state joins by min() too: a frame whose images fail and whose state differs
  // shows FAILED, the worse, with the state's notes still listed. STATE ranks above NO REFERENCE
  // because it is a regression (the CLI exits 1 for it), while a missing reference only asks for
  // --update.
  if (!state_differences.empty()) {
    row.outcome = std::min(row.outcome, Outcome::state);
    for (const std::string& d : state_differences) row.notes.push_back("state: " + d);
  }

  // A passing frame gets only a thumbnail of its reference, so a whole shot can be reviewed in one
  // window (report.h); anything else gets full-size new, reference and difference pictures, what a
  // reviewer needs to judge it.
  if (row.outcome == Outcome::ok && ref) {
    row.thumb_png = write_thumbnail(*ref, settings, files.frame, row.notes);
  } else if (row.outcome != Outcome::ok) {
    if (fresh) {
      row.new_png = picture(
          "new", [&](const std::string& p) { return render::write_display_png(p, *fresh); });
    }
    if (ref) {
      row.ref_png =
          picture("ref", [&](const std::string& p) { return render::write_display_png(p, *ref); });
    }
    if (row.compared) {
      row.diff_png = picture(
          "diff", [&](const std::string& p) { return render::write_diff_png(p, *fresh, *ref); });
    }
  }

  std::string details;
  for (const std::string& n : row.notes) details += n + "\n";
  if (row.compared) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%.4f %% of pixels over the fail threshold (%s)\n",
                  row.failed_percent, row.thresholds.c_str());
    details += buf;
  }
  junit.details = details;
  switch (row.outcome) {
    case Outcome::ok:
      junit.result = JunitCase::Result::passed;
      break;
    // Warnings and updates pass (they must not fail CI) but carry their details as output, so the
    // CI log shows what was close or what was rewritten.
    case Outcome::warned:
    case Outcome::updated:
      junit.result = JunitCase::Result::passed;
      junit.output = details;
      break;
    case Outcome::skipped:
      junit.result = JunitCase::Result::skipped;
      break;
    // JUnit's "error" is a test that could not run, its "failure" one that ran and found a
    // difference: a frame with no image, an unreadable one, no reference or a size mismatch was
    // never compared, so CI tells a broken setup from a regression (the CLI's exit code makes the
    // same split).
    case Outcome::no_output:
    case Outcome::unreadable:
    case Outcome::no_reference:
    case Outcome::mismatch:
      junit.result = JunitCase::Result::error;
      break;
    default:
      junit.result = JunitCase::Result::failure;
  }
  junit.message = std::string(label(row.outcome)) +
                  (row.notes.empty() ? std::string() : ": " + row.notes.front());
  junit.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

ReportRow updated_frame(const FrameFiles& files, const FrameCheckSettings& settings) {
  ReportRow row;
  row.case_name = settings.case_name;
  row.frame = files.frame;
  row.time_s = files.time_s;
  // Update mode trusts the reference it just wrote, but reads it back for the thumbnail: an
  // unreadable file is noted on the row rather than found at the next check.
  row.outcome = Outcome::updated;
  row.notes.push_back("reference written: " + files.ref);
  auto image = render::read_channels(files.ref, settings.channels);
  if (!image) {
    row.notes.push_back(image.error().message);
    return row;
  }
  row.thumb_png = write_thumbnail(*image, settings, files.frame, row.notes);
  return row;
}

}  // namespace xanim::scenes::check

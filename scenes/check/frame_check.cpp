// SPDX-License-Identifier: MIT
#include "scenes/check/frame_check.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <system_error>

namespace xanim::check {
namespace {

namespace fs = std::filesystem;

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string frame_digits(long frame) {
  char buf[32];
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
  return s.empty() ? "check" : s;
}

}  // namespace

std::string describe(const render::CompareThresholds& t) {
  std::string s = "fail " + number(t.fail);
  if (t.fail_relative > 0) s += ", fail-relative " + number(t.fail_relative);
  s += ", fail-percent " + number(t.fail_percent) + " %";
  if (std::isfinite(t.hard_fail)) s += ", hard-fail " + number(t.hard_fail);
  if (t.allow_failures > 0) s += ", allow-failures " + std::to_string(t.allow_failures);
  s += ", warn " + number(t.warn);
  if (t.warn_relative > 0) s += ", warn-relative " + number(t.warn_relative);
  s += ", warn-percent " + number(t.warn_percent) + " %";
  if (std::isfinite(t.hard_warn)) s += ", hard-warn " + number(t.hard_warn);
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

  const std::string stem = "png/" + file_stem(settings.case_name) + "." + frame_digits(files.frame);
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
  if (!state_differences.empty()) {
    row.outcome = std::min(row.outcome, Outcome::state);
    for (const std::string& d : state_differences) row.notes.push_back("state: " + d);
  }

  if (row.outcome != Outcome::ok) {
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
    case Outcome::warned:
    case Outcome::updated:
      junit.result = JunitCase::Result::passed;
      junit.output = details;
      break;
    case Outcome::skipped:
      junit.result = JunitCase::Result::skipped;
      break;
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

}  // namespace xanim::check

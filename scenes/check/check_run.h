// SPDX-License-Identifier: MIT
//
// `xanim check` without its command line: given the job the flags describe (after check.json's
// flags were applied to them, scenes/pipeline/command_job.h), render the frames (or take them
// from a folder), then either compare them and the controller's state with the references —
// the HTML report, JUnit XML, a verdict — or, with `update`, make them the references (the
// frames, timeline.json, check.json, and a report to review them).
//
//   the job's outputs   the fresh frames go to REPORT/frames/ (or --out; --images: read, never
//                       rendered, and one missing there is that frame's NO OUTPUT row, not the
//                       job's error); preview movies only when the check was given --preview; a
//                       check never renders into the references' folder (a usage error)
//   the render          run_render_job; its warnings reach the observer and the report
//   update              frames copied into REFS under the references' names by the atomic rule
//                       (from --images: every frame must be there, or an input error naming it),
//                       extra reference frames of a whole-shot update removed, timeline.json
//                       merged (fresh frames replace those of the same number), check.json
//                       written with `recorded_flags` and the frames it now holds
//   check               the state against REFS/timeline.json (a header row), each frame against
//                       its reference (check_frame), each extra reference frame an error;
//                       report.html, JUnit XML when asked
//
// Nothing here prints: what a command line shows goes through the observer, and the summary is
// the result.
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "base/expected.h"
#include "render/image_compare.h"
#include "scenes/check/check_json.h"
#include "scenes/check/report.h"
#include "scenes/check/state_compare.h"
#include "scenes/pipeline/command_job.h"
#include "scenes/pipeline/render_job.h"

namespace xanim::scenes::check {

struct CheckRequest {
  std::string refs;                  // the references' folder, as given (messages name it so)
  std::string images;                // "" render; else take the frames from this folder
  bool update = false;               // write the fresh frames and timeline into `refs`
  std::string report_dir = "check";  // report.html, png/, and the rendered frames' frames/
  std::string junit;                 // JUnit XML path, "" = none
  std::vector<std::string> channels{"R", "G", "B", "A"};
  render::CompareThresholds thresholds;
  double state_tolerance = kDefaultStateTolerance;
  // The references' check.json as read before the job was made (read_check_json), if any.
  std::optional<CheckJson> stored;
  // The run's settings (every recorded flag: given, taken from check.json, or a comparison
  // flag's default), written into check.json by an update, its frame choice adjusted by
  // frames_after_update.
  std::vector<Flag> recorded_flags;
  // --frames or --duration was given on the command line (a part of the shot: extra reference
  // frames cannot be told).
  bool range_given = false;
  // The command that makes this run's frames the references, for the report and check.json.
  std::string update_command;
  // When the check started (the report and JUnit give the time it took).
  std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();
};

// What a command line shows while a check runs (every hook optional). Warnings and the plan come
// as from the render job; on_loaded's warnings are passed on as on_warning.
class CheckObserver : public scenes::pipeline::JobObserver {
 public:
  // Something the reader must know first (references missing, check.json naming other files);
  // it is in the report too.
  virtual void on_note(const std::string& /*note*/) {}
  // The render job failed (before the error is returned): the job's settings may be to blame.
  virtual void on_job_failed() {}
  // A report row as it is decided: the controller state's row (frame < 0), then each frame's and
  // each extra reference's, in order. Not during an update.
  virtual void on_row(const ReportRow& /*row*/) {}
};

struct CheckResult {
  std::string report;  // report.html's path
  long frames = 0;     // frames checked (or written, with update)
  long failing = 0;    // rows that are failures (is_failure)
  // A frame or the state differs from its reference (the exit status of a regression).
  bool regression = false;
  // Some frame could not be compared (a missing, extra or unreadable file, a size or channel
  // mismatch), and — when `regression` is false — nothing differed.
  bool unusable = false;
  // With update: extra reference frames removed (outside the whole shot just written).
  long removed = 0;
};

// Checks (or updates) `command`'s frames against `request.refs`; `command.job` is changed to
// write where a check writes (see above). Errors: a usage error for fresh frames into the
// references (or an output pattern that cannot be), the render job's own, output errors for
// what cannot be written (references, timeline.json, check.json, the report, JUnit). A frame
// that cannot be compared is not an error but its row's outcome.
Expected<CheckResult> run_check(const CheckRequest& request, scenes::pipeline::CommandJob& command,
                                CheckObserver* observer = nullptr);

}  // namespace xanim::scenes::check

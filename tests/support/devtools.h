// SPDX-License-Identifier: MIT
//
// Test support: a headless Chromium driven through the DevTools protocol over
// --remote-debugging-pipe (requests and replies are JSON texts, each ended by a NUL byte; the
// browser reads ours on its fd 3 and writes its own on fd 4), so no websocket library is
// needed. Every wait has a deadline: a test fails, it never hangs.
#pragma once

#include "base/expected.h"

#include <nlohmann/json.hpp>

#include <sys/types.h>
#include <filesystem>
#include <string>
#include <vector>

namespace xanim::test_support {

class Chromium {
 public:
  // Starts `chromium` from PATH headless with a fresh, empty profile in `profile_dir` (created)
  // and the flags that keep it off the network; its stderr goes to `profile_dir`/stderr.log.
  static Expected<Chromium> launch(const std::filesystem::path& profile_dir);

  Chromium(Chromium&& other) noexcept;
  Chromium& operator=(Chromium&&) = delete;
  Chromium(const Chromium&) = delete;
  Chromium& operator=(const Chromium&) = delete;
  ~Chromium();  // Browser.close, then SIGKILL if it has not exited within 5 s

  // One command; `session` "" is the browser itself. The reply's "result", or an Error with the
  // protocol's message (or a timeout).
  Expected<nlohmann::json> call(const std::string& method, nlohmann::json params = {},
                                const std::string& session = "", double timeout_s = 20);

  // Waits for an event of `method` on `session` at index `from` or later of events() (every
  // event received so far, in order; commands read events while they wait for their reply).
  Expected<nlohmann::json> wait_event(const std::string& method, const std::string& session,
                                      std::size_t from, double timeout_s = 20);
  const std::vector<nlohmann::json>& events() const { return events_; }

 private:
  Chromium() = default;
  Expected<void> send(const nlohmann::json& message);
  // Reads one message (waiting at most until `deadline_ms` of CLOCK_MONOTONIC).
  Expected<nlohmann::json> receive(long long deadline_ms);

  pid_t pid_ = -1;
  int to_browser_ = -1;
  int from_browser_ = -1;
  long long next_id_ = 1;
  std::string buffer_;
  std::vector<nlohmann::json> events_;
};

// A page (tab) of a Chromium, attached with a flat session, Runtime/Page/Log enabled so console
// messages, exceptions and failed loads are collected.
class BrowserPage {
 public:
  // Opens a new tab of `width` x `height` CSS pixels.
  static Expected<BrowserPage> open(Chromium& browser, int width, int height);

  // Navigates and waits for the load event and then for `ready_js` (a JS expression) to be
  // true.
  Expected<void> navigate(const std::string& url, const std::string& ready_js);
  // Polls the JS expression `condition` until it is true (at most `timeout_s`).
  Expected<void> wait_for(const std::string& condition, double timeout_s = 20);
  // Runtime.evaluate, awaiting promises; the value (returnByValue), or the exception's text.
  Expected<nlohmann::json> eval(const std::string& expression);
  // A real click (mouse pressed and released) at viewport CSS pixels.
  Expected<void> click(double x, double y);
  // A key press: `key` as KeyboardEvent.key ("ArrowRight", " "), `code`, Windows key code.
  Expected<void> key(const std::string& key, const std::string& code, int key_code,
                     bool shift = false);
  // A PNG of the viewport, or of the whole page (beyond the viewport), as bytes.
  Expected<std::string> screenshot(bool full_page);
  // Console errors, uncaught exceptions and error log entries (failed loads) since the last
  // call, as readable lines.
  std::vector<std::string> take_problems();

 private:
  BrowserPage(Chromium& browser, std::string session) : browser_(&browser), session_(session) {}
  Chromium* browser_;
  std::string session_;
  std::size_t seen_events_ = 0;
};

// Base64 (RFC 4648 4) to bytes; an empty string on bad input.
std::string decode_base64(const std::string& text);

}  // namespace xanim::test_support

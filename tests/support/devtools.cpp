// SPDX-License-Identifier: MIT
#include "tests/support/devtools.h"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <ctime>

extern char** environ;

namespace xanim::test_support {

namespace {

long long now_ms() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<long long>(ts.tv_sec) * 1000 + ts.tv_nsec / 1000000;
}

}  // namespace

Expected<Chromium> Chromium::launch(const std::filesystem::path& profile_dir) {
  std::error_code ec;
  std::filesystem::remove_all(profile_dir, ec);
  std::filesystem::create_directories(profile_dir, ec);
  if (ec) return xanim::unexpected("cannot create " + profile_dir.string());

  int to[2], from[2];
  if (pipe2(to, O_CLOEXEC) != 0 || pipe2(from, O_CLOEXEC) != 0) {
    return xanim::unexpected(std::string("pipe: ") + std::strerror(errno));
  }
  // The flags the machine needs: without the background-networking ones Chromium waits on the
  // closed network. --remote-debugging-pipe reads commands on fd 3 and writes on fd 4.
  const std::string profile = "--user-data-dir=" + profile_dir.string();
  std::vector<std::string> args = {"chromium",
                                   "--headless",
                                   "--no-sandbox",
                                   "--disable-gpu",
                                   "--disable-quic",
                                   "--no-first-run",
                                   "--disable-background-networking",
                                   "--disable-component-update",
                                   "--disable-sync",
                                   "--disable-extensions",
                                   "--hide-scrollbars",
                                   "--mute-audio",
                                   "--remote-debugging-pipe",
                                   profile,
                                   "about:blank"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  // dup2 clears close-on-exec on the copies; the originals close at exec.
  posix_spawn_file_actions_adddup2(&actions, to[0], 3);
  posix_spawn_file_actions_adddup2(&actions, from[1], 4);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  const std::string log = (profile_dir / "stderr.log").string();
  posix_spawn_file_actions_addopen(&actions, 2, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  const int spawned = posix_spawnp(&pid, "chromium", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(to[0]);
  close(from[1]);
  if (spawned != 0) {
    close(to[1]);
    close(from[0]);
    return xanim::unexpected(std::string("cannot start chromium (scripts/bootstrap.sh installs "
                                         "it): ") +
                             std::strerror(spawned));
  }
  Chromium c;
  c.pid_ = pid;
  c.to_browser_ = to[1];
  c.from_browser_ = from[0];
  // A first command proves the pipe works (and that this is a DevTools-capable build).
  auto version = c.call("Browser.getVersion", nlohmann::json::object(), "", 30);
  if (!version) return xanim::unexpected(version.error().with_context("chromium did not answer"));
  return c;
}

Chromium::Chromium(Chromium&& o) noexcept
    : pid_(o.pid_),
      to_browser_(o.to_browser_),
      from_browser_(o.from_browser_),
      next_id_(o.next_id_),
      buffer_(std::move(o.buffer_)),
      events_(std::move(o.events_)) {
  o.pid_ = -1;
  o.to_browser_ = -1;
  o.from_browser_ = -1;
}

Chromium::~Chromium() {
  if (pid_ <= 0) return;
  // Browser.close lets Chromium flush and exit; the reply may never come, so no wait for it.
  (void)send({{"id", next_id_++}, {"method", "Browser.close"}});
  close(to_browser_);
  const long long deadline = now_ms() + 5000;
  int status = 0;
  while (waitpid(pid_, &status, WNOHANG) == 0) {
    if (now_ms() > deadline) {
      kill(pid_, SIGKILL);
      waitpid(pid_, &status, 0);
      break;
    }
    usleep(20000);
  }
  close(from_browser_);
}

Expected<void> Chromium::send(const nlohmann::json& message) {
  std::string text = message.dump();
  text.push_back('\0');
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = write(to_browser_, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return xanim::unexpected(std::string("write to chromium: ") + std::strerror(errno));
    done += static_cast<std::size_t>(n);
  }
  return ok();
}

Expected<nlohmann::json> Chromium::receive(long long deadline_ms) {
  for (;;) {
    const std::size_t end = buffer_.find('\0');
    if (end != std::string::npos) {
      std::string text = buffer_.substr(0, end);
      buffer_.erase(0, end + 1);
      auto parsed = nlohmann::json::parse(text, nullptr, false);
      if (parsed.is_discarded())
        return xanim::unexpected("chromium sent a message that is no JSON");
      return parsed;
    }
    const long long left = deadline_ms - now_ms();
    if (left <= 0) return xanim::unexpected("timed out waiting for chromium");
    pollfd p{from_browser_, POLLIN, 0};
    const int r = poll(&p, 1, static_cast<int>(std::min<long long>(left, 1000)));
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) return xanim::unexpected(std::string("poll: ") + std::strerror(errno));
    if (r == 0) continue;
    char chunk[65536];
    const ssize_t n = read(from_browser_, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return xanim::unexpected("chromium closed the pipe (see its stderr.log)");
    buffer_.append(chunk, static_cast<std::size_t>(n));
  }
}

Expected<nlohmann::json> Chromium::call(const std::string& method, nlohmann::json params,
                                        const std::string& session, double timeout_s) {
  const long long id = next_id_++;
  nlohmann::json message = {{"id", id}, {"method", method}, {"params", std::move(params)}};
  if (!session.empty()) message["sessionId"] = session;
  if (auto sent = send(message); !sent) return xanim::unexpected(sent.error());
  const long long deadline = now_ms() + static_cast<long long>(timeout_s * 1000);
  for (;;) {
    auto m = receive(deadline);
    if (!m) return xanim::unexpected(m.error().with_context(method));
    if (m->contains("id") && (*m)["id"] == id) {
      if (m->contains("error")) {
        return xanim::unexpected(method + ": " + (*m)["error"].value("message", std::string("?")));
      }
      return m->value("result", nlohmann::json::object());
    }
    if (m->contains("method")) events_.push_back(std::move(*m));
  }
}

Expected<nlohmann::json> Chromium::wait_event(const std::string& method, const std::string& session,
                                              std::size_t from, double timeout_s) {
  const long long deadline = now_ms() + static_cast<long long>(timeout_s * 1000);
  for (std::size_t i = from;; ++i) {
    while (i >= events_.size()) {
      auto m = receive(deadline);
      if (!m) return xanim::unexpected(m.error().with_context("waiting for " + method));
      if (m->contains("method")) events_.push_back(std::move(*m));
    }
    const nlohmann::json& e = events_[i];
    if (e.value("method", std::string()) == method &&
        e.value("sessionId", std::string()) == session) {
      return e.value("params", nlohmann::json::object());
    }
  }
}

Expected<BrowserPage> BrowserPage::open(Chromium& browser, int width, int height) {
  auto target = browser.call("Target.createTarget", {{"url", "about:blank"}});
  if (!target) return xanim::unexpected(target.error());
  auto attached = browser.call("Target.attachToTarget",
                               {{"targetId", (*target)["targetId"]}, {"flatten", true}});
  if (!attached) return xanim::unexpected(attached.error());
  BrowserPage page(browser, (*attached)["sessionId"].get<std::string>());
  page.seen_events_ = browser.events().size();
  for (const char* domain : {"Runtime.enable", "Page.enable", "Log.enable"}) {
    auto r = browser.call(domain, nlohmann::json::object(), page.session_);
    if (!r) return xanim::unexpected(r.error());
  }
  auto metrics = browser.call(
      "Emulation.setDeviceMetricsOverride",
      {{"width", width}, {"height", height}, {"deviceScaleFactor", 1}, {"mobile", false}},
      page.session_);
  if (!metrics) return xanim::unexpected(metrics.error());
  return page;
}

Expected<void> BrowserPage::navigate(const std::string& url, const std::string& ready_js) {
  const std::size_t from = browser_->events().size();
  auto nav = browser_->call("Page.navigate", {{"url", url}}, session_);
  if (!nav) return xanim::unexpected(nav.error());
  if (nav->contains("errorText")) {
    return xanim::unexpected(url + ": " + (*nav)["errorText"].get<std::string>());
  }
  auto loaded = browser_->wait_event("Page.loadEventFired", session_, from);
  if (!loaded) return xanim::unexpected(loaded.error().with_context(url));
  auto ready = wait_for(ready_js);
  if (!ready) return xanim::unexpected(ready.error().with_context(url));
  return ok();
}

Expected<void> BrowserPage::wait_for(const std::string& condition, double timeout_s) {
  const long long deadline = now_ms() + static_cast<long long>(timeout_s * 1000);
  for (;;) {
    auto ready = eval("Boolean(" + condition + ")");
    if (!ready) return xanim::unexpected(ready.error());
    if (*ready == true) return ok();
    if (now_ms() > deadline) return xanim::unexpected("never became true: " + condition);
    usleep(10000);
  }
}

Expected<nlohmann::json> BrowserPage::eval(const std::string& expression) {
  auto r = browser_->call(
      "Runtime.evaluate",
      {{"expression", expression}, {"returnByValue", true}, {"awaitPromise", true}}, session_);
  if (!r) return xanim::unexpected(r.error());
  if (r->contains("exceptionDetails")) {
    const auto& d = (*r)["exceptionDetails"];
    std::string text = d.value("text", std::string("exception"));
    if (d.contains("exception")) {
      text.append(" ").append(d["exception"].value("description", std::string()));
    }
    return xanim::unexpected(expression.substr(0, 80) + ": " + text);
  }
  return (*r)["result"].value("value", nlohmann::json());
}

Expected<void> BrowserPage::click(double x, double y) {
  for (const char* type : {"mouseMoved", "mousePressed", "mouseReleased"}) {
    auto r = browser_->call("Input.dispatchMouseEvent",
                            {{"type", type},
                             {"x", x},
                             {"y", y},
                             {"button", std::string(type) == "mouseMoved" ? "none" : "left"},
                             {"clickCount", std::string(type) == "mouseMoved" ? 0 : 1}},
                            session_);
    if (!r) return xanim::unexpected(r.error());
  }
  return ok();
}

Expected<void> BrowserPage::key(const std::string& key_name, const std::string& code, int key_code,
                                bool shift) {
  const int modifiers = shift ? 8 : 0;  // Input.dispatchKeyEvent: 8 = Shift
  for (const char* type : {"keyDown", "keyUp"}) {
    nlohmann::json params = {{"type", type},
                             {"key", key_name},
                             {"code", code},
                             {"windowsVirtualKeyCode", key_code},
                             {"modifiers", modifiers}};
    if (std::string(type) == "keyDown" && key_name.size() == 1) params["text"] = key_name;
    auto r = browser_->call("Input.dispatchKeyEvent", params, session_);
    if (!r) return xanim::unexpected(r.error());
  }
  return ok();
}

Expected<std::string> BrowserPage::screenshot(bool full_page) {
  nlohmann::json params = {{"format", "png"}};
  if (full_page) {
    auto metrics = browser_->call("Page.getLayoutMetrics", nlohmann::json::object(), session_);
    if (!metrics) return xanim::unexpected(metrics.error());
    const auto& size = (*metrics)["cssContentSize"];
    params["captureBeyondViewport"] = true;
    params["clip"] = {
        {"x", 0}, {"y", 0}, {"width", size["width"]}, {"height", size["height"]}, {"scale", 1}};
  }
  auto shot = browser_->call("Page.captureScreenshot", params, session_, 60);
  if (!shot) return xanim::unexpected(shot.error());
  return decode_base64((*shot)["data"].get<std::string>());
}

std::vector<std::string> BrowserPage::take_problems() {
  std::vector<std::string> out;
  const auto& events = browser_->events();
  for (; seen_events_ < events.size(); ++seen_events_) {
    const nlohmann::json& e = events[seen_events_];
    if (e.value("sessionId", std::string()) != session_) continue;
    const std::string method = e.value("method", std::string());
    const nlohmann::json& p = e.value("params", nlohmann::json::object());
    if (method == "Runtime.exceptionThrown") {
      const auto& d = p["exceptionDetails"];
      std::string text = d.value("text", std::string());
      if (d.contains("exception")) {
        text.append(" ").append(d["exception"].value("description", std::string()));
      }
      out.push_back(std::string("exception: ").append(text));
    } else if (method == "Runtime.consoleAPICalled") {
      const std::string type = p.value("type", std::string());
      if (type != "error" && type != "warning" && type != "assert") continue;
      std::string text = std::string("console.").append(type).append(":");
      for (const auto& a : p.value("args", nlohmann::json::array())) {
        text.append(" ").append(a.contains("value") ? a["value"].dump()
                                                    : a.value("description", std::string()));
      }
      out.push_back(text);
    } else if (method == "Log.entryAdded") {
      const auto& entry = p["entry"];
      const std::string level = entry.value("level", std::string());
      if (level != "error" && level != "warning") continue;
      out.push_back(std::string("log ")
                        .append(level)
                        .append(": ")
                        .append(entry.value("text", std::string()))
                        .append(" ")
                        .append(entry.value("url", std::string())));
    }
  }
  return out;
}

std::string decode_base64(const std::string& text) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  };
  std::string out;
  unsigned int bits = 0;
  int count = 0;
  for (const char c : text) {
    if (c == '=') break;
    const int v = value(c);
    if (v < 0) return {};
    bits = (bits << 6) | static_cast<unsigned int>(v);
    count += 6;
    if (count >= 8) {
      count -= 8;
      out.push_back(static_cast<char>((bits >> count) & 0xFFu));
    }
  }
  return out;
}

}  // namespace xanim::test_support

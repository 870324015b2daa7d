// SPDX-License-Identifier: MIT
//
// Test support: the smallest static web server that can serve a page folder — GET and HEAD of
// files under one root on 127.0.0.1 (an ephemeral port), one request per connection, on its own
// thread. Anything else answers 404 / 405; paths with ".." never leave the root.
#pragma once

#include "base/expected.h"

#include <atomic>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace xanim::test {

class StaticServer {
 public:
  static Expected<std::unique_ptr<StaticServer>> start(std::filesystem::path root);
  ~StaticServer();  // stops accepting and joins the thread

  int port() const { return port_; }
  std::string url(const std::string& path) const;  // "http://127.0.0.1:PORT/" + path
  // Every request line served, in order (for the test's report).
  std::vector<std::string> requests() const;

 private:
  StaticServer() = default;
  void serve();
  void answer(int client);

  std::filesystem::path root_;
  int listener_ = -1;
  int port_ = 0;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  mutable std::atomic_flag lock_ = ATOMIC_FLAG_INIT;
  std::vector<std::string> requests_;
};

}  // namespace xanim::test

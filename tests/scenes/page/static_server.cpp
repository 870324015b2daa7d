// SPDX-License-Identifier: MIT
#include "tests/scenes/page/static_server.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>

namespace xanim::test {

namespace {

std::string content_type(const std::filesystem::path& p) {
  const std::string ext = p.extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".png") return "image/png";
  if (ext == ".mp4") return "video/mp4";
  if (ext == ".json") return "application/json";
  return "application/octet-stream";
}

std::string percent_decode(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size()) {
      out.push_back(static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16)));
      i += 2;
    } else {
      out.push_back(s[i]);
    }
  }
  return out;
}

void send_all(int fd, const std::string& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = send(fd, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    done += static_cast<std::size_t>(n);
  }
}

}  // namespace

Expected<std::unique_ptr<StaticServer>> StaticServer::start(std::filesystem::path root) {
  std::unique_ptr<StaticServer> s(new StaticServer());
  s->root_ = std::move(root);
  s->listener_ = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (s->listener_ < 0) return xanim::unexpected(std::string("socket: ") + std::strerror(errno));
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  if (bind(s->listener_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 ||
      listen(s->listener_, 16) != 0) {
    return xanim::unexpected(std::string("bind/listen: ") + std::strerror(errno));
  }
  socklen_t len = sizeof addr;
  getsockname(s->listener_, reinterpret_cast<sockaddr*>(&addr), &len);
  s->port_ = ntohs(addr.sin_port);
  s->thread_ = std::thread([p = s.get()] { p->serve(); });
  return s;
}

StaticServer::~StaticServer() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  if (listener_ >= 0) close(listener_);
}

std::string StaticServer::url(const std::string& path) const {
  return "http://127.0.0.1:" + std::to_string(port_) + "/" + path;
}

std::vector<std::string> StaticServer::requests() const {
  while (lock_.test_and_set()) {
  }
  std::vector<std::string> out = requests_;
  lock_.clear();
  return out;
}

void StaticServer::serve() {
  while (!stop_) {
    pollfd p{listener_, POLLIN, 0};
    if (poll(&p, 1, 50) <= 0) continue;
    const int client = accept4(listener_, nullptr, nullptr, SOCK_CLOEXEC);
    if (client < 0) continue;
    answer(client);
    close(client);
  }
}

void StaticServer::answer(int client) {
  std::string request;
  char buf[4096];
  while (request.find("\r\n\r\n") == std::string::npos && request.size() < 65536) {
    pollfd p{client, POLLIN, 0};
    if (poll(&p, 1, 2000) <= 0) return;
    const ssize_t n = recv(client, buf, sizeof buf, 0);
    if (n <= 0) return;
    request.append(buf, static_cast<std::size_t>(n));
  }
  const std::string line = request.substr(0, request.find("\r\n"));
  while (lock_.test_and_set()) {
  }
  requests_.push_back(line);
  lock_.clear();
  const std::size_t sp1 = line.find(' ');
  const std::size_t sp2 = line.find(' ', sp1 + 1);
  const std::string method = line.substr(0, sp1);
  std::string target = sp1 == std::string::npos ? "" : line.substr(sp1 + 1, sp2 - sp1 - 1);
  target = percent_decode(target.substr(0, target.find_first_of("?#")));
  auto reply = [&](const std::string& status, const std::string& type, const std::string& body) {
    std::string head = "HTTP/1.1 " + status + "\r\nContent-Type: " + type +
                       "\r\nContent-Length: " + std::to_string(body.size()) +
                       "\r\nConnection: close\r\n\r\n";
    send_all(client, method == "HEAD" ? head : head + body);
  };
  if (method != "GET" && method != "HEAD") {
    reply("405 Method Not Allowed", "text/plain", "GET only\n");
    return;
  }
  if (target.empty() || target[0] != '/' || target.find("..") != std::string::npos) {
    reply("404 Not Found", "text/plain", "not found\n");
    return;
  }
  std::filesystem::path path = root_ / target.substr(1);
  if (std::filesystem::is_directory(path)) path /= "index.html";
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    reply("404 Not Found", "text/plain", "not found\n");
    return;
  }
  const std::string body((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  reply("200 OK", content_type(path), body);
}

}  // namespace xanim::test

#include "app/live_server.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "core/errors.h"
#include "core/log.h"
#include "experiments/live_page.h"

namespace sa::app {
namespace {

constexpr size_t kMaxPending = 8u << 20;

// Writes all of `text` to a blocking socket (the page, the events' opening); false on error.
bool send_all(int fd, const std::string& text) {
  size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::send(fd, text.data() + done, text.size() - done, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<size_t>(n);
  }
  return true;
}

std::string sse(const std::string& event, const std::string& data) {
  return "event: " + event + "\ndata: " + data + "\n\n";
}

}  // namespace

LiveServer::LiveServer(int port, std::string header_line)
    : header_(std::move(header_line)), page_(exp::live_page_html()) {
  listen_fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
  if (listen_fd_ < 0) throw InputError("stream --serve: cannot open a socket");
  const int one = 1;
  ::setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = htons(static_cast<uint16_t>(port));
  if (::bind(listen_fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 ||
      ::listen(listen_fd_, 8) != 0) {
    const std::string why = std::strerror(errno);
    ::close(listen_fd_);
    throw InputError(
        fmt::format("stream --serve {}: cannot listen on 127.0.0.1:{}: {}", port, port, why));
  }
  socklen_t len = sizeof addr;
  ::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&addr), &len);
  port_ = ntohs(addr.sin_port);
  thread_ = std::thread([this] { serve(); });
}

LiveServer::~LiveServer() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  std::lock_guard<std::mutex> lock(mu_);
  for (Client& c : clients_) ::close(c.fd);
  ::close(listen_fd_);
}

void LiveServer::serve() {
  while (!stop_) {
    pollfd p{listen_fd_, POLLIN, 0};
    if (::poll(&p, 1, 50) <= 0) continue;
    const int fd = ::accept(listen_fd_, nullptr, nullptr);
    if (fd >= 0) answer(fd);
  }
}

// Reads the request line (a second at most) and answers it.
void LiveServer::answer(int fd) {
  timeval tv{1, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  std::string request;
  char buf[2048];
  while (request.find("\r\n\r\n") == std::string::npos && request.size() < 16384) {
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n <= 0) break;
    request.append(buf, static_cast<size_t>(n));
  }
  const size_t sp1 = request.find(' '), sp2 = request.find(' ', sp1 + 1);
  const std::string method = request.substr(0, sp1);
  std::string path = sp1 == std::string::npos ? "" : request.substr(sp1 + 1, sp2 - sp1 - 1);
  path = path.substr(0, path.find('?'));
  if (method == "GET" && path == "/events") {
    const std::string head =
        "HTTP/1.1 200 OK\r\nContent-Type: text/event-stream\r\nCache-Control: no-cache\r\n"
        "Connection: keep-alive\r\nAccess-Control-Allow-Origin: *\r\n\r\n";
    std::lock_guard<std::mutex> lock(mu_);
    if (!send_all(fd, head + sse("header", header_))) {
      ::close(fd);
      return;
    }
    ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);
    clients_.push_back({fd, ""});
    return;
  }
  if (path == "/favicon.ico") {  // none: "no content" rather than an error in the console
    send_all(fd, "HTTP/1.1 204 No Content\r\nConnection: close\r\n\r\n");
    ::close(fd);
    return;
  }
  const bool page = method == "GET" && (path == "/" || path == "/index.html");
  const std::string body = page ? page_ : "not found: " + path + "\n";
  send_all(fd, fmt::format("HTTP/1.1 {}\r\nContent-Type: {}\r\nContent-Length: {}\r\n"
                           "Connection: close\r\n\r\n",
                           page ? "200 OK" : "404 Not Found",
                           page ? "text/html; charset=utf-8" : "text/plain", body.size()) +
                   body);
  ::close(fd);
}

void LiveServer::flush(Client& c) {
  while (!c.pending.empty()) {
    const ssize_t n = ::send(c.fd, c.pending.data(), c.pending.size(), MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return;
    if (n <= 0) {
      ::close(c.fd);
      c.fd = -1;
      return;
    }
    c.pending.erase(0, static_cast<size_t>(n));
  }
}

void LiveServer::send_event(const std::string& event, const std::string& data) {
  const std::string text = sse(event, data);
  std::lock_guard<std::mutex> lock(mu_);
  for (Client& c : clients_) {
    c.pending += text;
    flush(c);
    if (c.fd >= 0 && c.pending.size() > kMaxPending) {
      log::warn("stream --serve: a client fell {} MiB behind; dropped", kMaxPending >> 20);
      ::close(c.fd);
      c.fd = -1;
    }
  }
  clients_.erase(
      std::remove_if(clients_.begin(), clients_.end(), [](const Client& c) { return c.fd < 0; }),
      clients_.end());
}

void LiveServer::publish(const std::string& frame_line) { send_event("frame", frame_line); }

void LiveServer::finish(const std::string& summary) {
  send_event("end", summary);
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  // What the clients have not taken yet, for up to a second.
  for (int i = 0; i < 20; ++i) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      bool left = false;
      for (Client& c : clients_) {
        if (c.fd >= 0) flush(c);
        left |= c.fd >= 0 && !c.pending.empty();
      }
      if (!left) break;
    }
    ::usleep(50000);
  }
}

int LiveServer::clients() const {
  std::lock_guard<std::mutex> lock(mu_);
  return static_cast<int>(clients_.size());
}

}  // namespace sa::app

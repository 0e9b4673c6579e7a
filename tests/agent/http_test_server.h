// A real HTTP/1.1 server on 127.0.0.1 for the agent tests: a thread accepts connections on an
// ephemeral port, reads each request (headers and Content-Length body) and answers what the
// test's handler returns. Stops (and joins) when the object dies.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace sa::test {

struct HttpRequest {
  std::string method, path, body;
  std::map<std::string, std::string> headers;  // lower-case names
};

struct HttpReply {
  int status = 200;
  std::string body;
  std::vector<std::string> headers;  // extra "Name: value" lines
  double delay_s = 0;                // wait before answering (timeouts)
};

class HttpTestServer {
 public:
  explicit HttpTestServer(std::function<HttpReply(const HttpRequest&)> handler)
      : handler_(std::move(handler)) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    int one = 1;
    ::setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    addr.sin_port = 0;
    ::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr));
    socklen_t len = sizeof(addr);
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&addr), &len);
    port_ = ntohs(addr.sin_port);
    ::listen(fd_, 16);
    thread_ = std::thread([this] { serve(); });
  }
  ~HttpTestServer() {
    stop_ = true;
    thread_.join();
    ::close(fd_);
  }
  std::string url() const { return "http://127.0.0.1:" + std::to_string(port_); }
  std::vector<HttpRequest> requests() {
    std::lock_guard<std::mutex> lock(mutex_);
    return requests_;
  }

 private:
  void serve() {
    while (!stop_) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 50) <= 0) continue;
      int client = ::accept(fd_, nullptr, nullptr);
      if (client < 0) continue;
      handle(client);
      ::close(client);
    }
  }
  void handle(int client) {
    std::string data;
    char buf[65536];
    size_t header_end = std::string::npos, need = 0;
    while (true) {
      pollfd p{client, POLLIN, 0};
      if (::poll(&p, 1, 2000) <= 0) return;
      ssize_t n = ::recv(client, buf, sizeof(buf), 0);
      if (n <= 0) return;
      data.append(buf, static_cast<size_t>(n));
      if (header_end == std::string::npos) {
        header_end = data.find("\r\n\r\n");
        if (header_end == std::string::npos) continue;
        auto pos = data.find("ontent-Length:");
        if (pos == std::string::npos) pos = data.find("ontent-length:");
        need = pos != std::string::npos && pos < header_end ? std::stoul(data.substr(pos + 14)) : 0;
      }
      if (data.size() >= header_end + 4 + need) break;
    }
    HttpRequest req;
    size_t line_end = data.find("\r\n");
    std::string first = data.substr(0, line_end);
    req.method = first.substr(0, first.find(' '));
    req.path = first.substr(first.find(' ') + 1, first.rfind(' ') - first.find(' ') - 1);
    size_t at = line_end + 2;
    while (at < header_end) {
      size_t e = data.find("\r\n", at);
      std::string line = data.substr(at, e - at);
      auto colon = line.find(':');
      std::string name = line.substr(0, colon);
      for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      std::string value = line.substr(colon + 1);
      while (!value.empty() && value.front() == ' ') value.erase(0, 1);
      req.headers[name] = value;
      at = e + 2;
    }
    req.body = data.substr(header_end + 4, need);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      requests_.push_back(req);
    }
    HttpReply reply = handler_(req);
    auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(reply.delay_s);
    while (!stop_ && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    std::string out = "HTTP/1.1 " + std::to_string(reply.status) + " X\r\n";
    out += "Content-Type: application/json\r\nConnection: close\r\n";
    for (const auto& h : reply.headers) out += h + "\r\n";
    out += "Content-Length: " + std::to_string(reply.body.size()) + "\r\n\r\n" + reply.body;
    ::send(client, out.data(), out.size(), MSG_NOSIGNAL);
  }

  std::function<HttpReply(const HttpRequest&)> handler_;
  int fd_ = -1;
  int port_ = 0;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::mutex mutex_;
  std::vector<HttpRequest> requests_;
};

// An OpenAI chat completion answering `content` (a module's JSON reply) as its message.
inline HttpReply chat_completion(const nlohmann::json& content) {
  nlohmann::json j = {{"choices",
                       {{{"index", 0},
                         {"message", {{"role", "assistant"}, {"content", content.dump()}}},
                         {"finish_reason", "stop"}}}}};
  return {200, j.dump()};
}

// A chat request's body, parsed, and the module it asks for (its json_schema's name).
inline nlohmann::json request_json(const HttpRequest& r) { return nlohmann::json::parse(r.body); }
inline std::string requested_module(const HttpRequest& r) {
  return request_json(r)["response_format"]["json_schema"]["name"].get<std::string>();
}

// The image URL a chat request's last message carries ("data:image/png;base64,..."), or "".
inline std::string request_image_url(const HttpRequest& r) {
  const nlohmann::json content = request_json(r)["messages"].back()["content"];
  if (!content.is_array()) return "";
  for (const auto& part : content)
    if (part.value("type", "") == "image_url") return part["image_url"]["url"].get<std::string>();
  return "";
}

}  // namespace sa::test

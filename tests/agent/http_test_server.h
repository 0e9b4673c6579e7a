// A real HTTP/1.1 server on 127.0.0.1 for the agent tests, on cpp-httplib (as the stream's live
// server): an ephemeral port, one request at a time (the tests' timings assume it), each answered
// with what the test's handler returns, the connection closed after it. Stops (and joins) when
// the object dies.
#pragma once

#include <httplib.h>
#include <sys/socket.h>

#include <nlohmann/json.hpp>

#include <atomic>
#include <cctype>
#include <chrono>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace sa::test {

struct HttpRequest {
  std::string method, path, body;              // path: the request's target, its query included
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
    server_.new_task_queue = [] { return new httplib::ThreadPool(1); };
    server_.set_keep_alive_max_count(1);
    server_.set_socket_options([](socket_t sock) {
      int yes = 1;
      ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    });
    auto answer = [this](const httplib::Request& req, httplib::Response& res,
                         const httplib::ContentReader& read) { handle(req, res, &read); };
    auto answer_bodyless = [this](const httplib::Request& req, httplib::Response& res) {
      handle(req, res, nullptr);
    };
    server_.Post(".*", answer);
    server_.Put(".*", answer);
    server_.Get(".*", answer_bodyless);
    server_.Delete(".*", answer_bodyless);
    port_ = server_.bind_to_any_port("127.0.0.1");
    thread_ = std::thread([this] { server_.listen_after_bind(); });
    // Until its loop runs: a stop() before that is lost, and the join would wait forever.
    for (int i = 0; i < 500 && !server_.is_running(); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ~HttpTestServer() {
    stop_ = true;
    server_.stop();
    thread_.join();
  }
  std::string url() const { return "http://127.0.0.1:" + std::to_string(port_); }
  std::vector<HttpRequest> requests() {
    std::lock_guard<std::mutex> lock(mutex_);
    return requests_;
  }

 private:
  void handle(const httplib::Request& in, httplib::Response& res,
              const httplib::ContentReader* read) {
    HttpRequest req;
    req.method = in.method;
    req.path = in.target.empty() ? in.path : in.target;
    for (const auto& [name, value] : in.headers) {
      std::string lower = name;
      for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      req.headers[lower] = value;
    }
    // The body as sent; a multipart upload's as each part's Content-Disposition line and content
    // (httplib hands those over, not the raw bytes).
    const bool multipart =
        req.headers["content-type"].find("multipart/form-data") != std::string::npos;
    auto append = [&req](const char* data, size_t n) {
      req.body.append(data, n);
      return true;
    };
    if (read && multipart)
      (*read)(
          [&req](const httplib::MultipartFormData& part) {
            req.body += "\r\nContent-Disposition: form-data; name=\"" + part.name + "\"" +
                        (part.filename.empty() ? "" : "; filename=\"" + part.filename + "\"") +
                        "\r\n\r\n";
            return true;
          },
          append);
    else if (read)
      (*read)(append);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      requests_.push_back(req);
    }
    HttpReply reply = handler_(req);
    auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(reply.delay_s);
    while (!stop_ && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    res.status = reply.status;
    std::string type = "application/json";
    for (const auto& h : reply.headers) {
      const size_t colon = h.find(':');
      std::string name = h.substr(0, colon), value = h.substr(colon + 1);
      while (!value.empty() && value.front() == ' ') value.erase(0, 1);
      if (name == "Content-Type")
        type = value;
      else
        res.set_header(name.c_str(), value);
    }
    res.set_content(reply.body, type.c_str());
  }

  std::function<HttpReply(const HttpRequest&)> handler_;
  httplib::Server server_;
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

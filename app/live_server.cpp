#include "app/live_server.h"

#include <fmt/format.h>
#include <httplib.h>
#include <sys/socket.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "app/live_mic.h"
#include "core/errors.h"
#include "core/log.h"
#include "experiments/live_page.h"

namespace sa::app {
namespace {

constexpr size_t kMaxPending = 8u << 20;
// Each events client holds one of the server's threads for as long as it watches: the watchers
// are bounded so that the microphones' requests always find a thread.
constexpr int kMaxWatchers = 16;
constexpr int kThreads = kMaxWatchers + 8;

std::string sse(const std::string& event, const std::string& data) {
  return "event: " + event + "\ndata: " + data + "\n\n";
}

}  // namespace

bool is_loopback_host(const std::string& host) {
  return host.rfind("127.", 0) == 0 || host == "localhost" || host == "::1";
}

struct LiveServer::State {
  struct Client {
    std::deque<std::string> queue;  // events not yet written to it
    size_t bytes = 0;
    bool dropped = false;
  };

  httplib::Server server;
  int port = 0;
  std::string header, page;
  LiveServerOptions options;
  mutable std::mutex mu;
  std::condition_variable cv;
  std::vector<std::shared_ptr<Client>> clients;
  bool finished = false;
  std::thread thread;
  std::atomic<int> refusals{0};  // microphone requests refused

  // Queues `text` to every client (under mu).
  void queue_locked(const std::string& text) {
    for (auto& c : clients) {
      if (c->dropped) continue;
      if (c->bytes + text.size() > kMaxPending) {
        log::warn("stream --serve: a client fell {} MiB behind; dropped", kMaxPending >> 20);
        c->dropped = true;
        continue;
      }
      c->queue.push_back(text);
      c->bytes += text.size();
    }
  }

  // A microphone request: the page's origin only, then MicInputs' answer.
  void mic(const httplib::Request& req, httplib::Response& res,
           const std::function<MicReply(const std::string&, const std::string&)>& act) {
    MicReply r;
    if (!options.mic) {
      r = {404, "stream --serve: no microphone input (start the stream with --mic a or b)\n"};
    } else if (!own_origin(req)) {
      r = {403, fmt::format("stream --serve: origin {} is not the live page's\n",
                            req.get_header_value("Origin"))};
    } else {
      r = act(req.get_param_value("person"), req.get_param_value("token"));
    }
    // Logged, but a client sending refusals by the thousand does not flood the log: the first
    // 20, then every 100th.
    if (r.status != 200) {
      const int n = ++refusals;
      if (n <= 20 || n % 100 == 0)
        log::warn("stream --serve: {} refused ({}): {}{}", req.path, r.status,
                  r.body.substr(0, r.body.size() - 1),
                  n == 20  ? " (from here on every 100th refusal is logged)"
                  : n > 20 ? fmt::format(" ({} refusals so far)", n)
                           : "");
    }
    res.status = r.status;
    res.set_header("Cache-Control", "no-store");
    res.set_content(r.body, r.status == 200 ? "application/json" : "text/plain");
  }

  bool own_origin(const httplib::Request& req) const {
    if (!req.has_header("Origin")) return true;
    const std::string origin = req.get_header_value("Origin");
    for (const std::string& host :
         {std::string("127.0.0.1"), std::string("localhost"), options.host})
      if (origin == fmt::format("http://{}:{}", host, port)) return true;
    return std::find(options.allow_origins.begin(), options.allow_origins.end(), origin) !=
           options.allow_origins.end();
  }

  // Writes the client's queue as it fills; ends when the stream has finished (after what is
  // queued) or the client was dropped or went away.
  bool write_events(const std::shared_ptr<Client>& c, httplib::DataSink& sink) {
    std::unique_lock<std::mutex> lock(mu);
    cv.wait_for(lock, std::chrono::milliseconds(100),
                [&] { return !c->queue.empty() || c->dropped || finished; });
    while (!c->queue.empty() && !c->dropped) {
      const std::string text = std::move(c->queue.front());
      c->queue.pop_front();
      c->bytes -= text.size();
      lock.unlock();
      if (!sink.write(text.data(), text.size())) return false;
      lock.lock();
    }
    if (c->dropped) return false;
    if (finished) {
      lock.unlock();
      sink.done();
      return true;
    }
    lock.unlock();
    return sink.is_writable();
  }

  void events(const httplib::Request& req, httplib::Response& res) {
    if (!own_origin(req)) {
      log::warn("stream --serve: refused /events from origin {}", req.get_header_value("Origin"));
      res.status = 403;
      res.set_content(fmt::format("stream --serve: origin {} is not the live page's\n",
                                  req.get_header_value("Origin")),
                      "text/plain");
      return;
    }
    auto c = std::make_shared<Client>();
    {
      std::lock_guard<std::mutex> lock(mu);
      if (static_cast<int>(clients.size()) >= kMaxWatchers) {
        log::warn("stream --serve: refused /events: {} pages watch already", kMaxWatchers);
        res.status = 503;
        res.set_content(
            fmt::format("stream --serve: {} pages watch this stream already\n", kMaxWatchers),
            "text/plain");
        return;
      }
      c->queue.push_back(sse("header", header));
      c->bytes = c->queue.back().size();
      clients.push_back(c);
    }
    res.set_header("Cache-Control", "no-cache");
    res.set_chunked_content_provider(
        "text/event-stream",
        [this, c](size_t, httplib::DataSink& sink) { return write_events(c, sink); },
        [this, c](bool) {
          std::lock_guard<std::mutex> lock(mu);
          clients.erase(std::remove(clients.begin(), clients.end(), c), clients.end());
        });
  }

  void routes() {
    // SO_REUSEADDR alone: cpp-httplib's default, SO_REUSEPORT, would let a second stream listen
    // on the same port and take half of the first one's visitors.
    server.new_task_queue = [] { return new httplib::ThreadPool(kThreads); };
    server.set_socket_options([](socket_t sock) {
      int yes = 1;
      ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    });
    auto page_handler = [this](const httplib::Request&, httplib::Response& res) {
      res.set_content(page, "text/html; charset=utf-8");
    };
    server.Get("/", page_handler);
    server.Get("/index.html", page_handler);
    // None: "no content" rather than an error in the browser's console.
    server.Get("/favicon.ico",
               [](const httplib::Request&, httplib::Response& res) { res.status = 204; });
    server.Get("/events",
               [this](const httplib::Request& req, httplib::Response& res) { events(req, res); });
    server.Post("/mic/claim", [this](const httplib::Request& req, httplib::Response& res) {
      mic(req, res,
          [this](const std::string& p, const std::string&) { return options.mic->claim(p); });
    });
    server.Post("/mic/audio", [this](const httplib::Request& req, httplib::Response& res) {
      mic(req, res, [this, &req](const std::string& p, const std::string& token) {
        return options.mic->audio(p, token, req.body);
      });
    });
    server.Post("/mic/end", [this](const httplib::Request& req, httplib::Response& res) {
      mic(req, res, [this](const std::string& p, const std::string& token) {
        return options.mic->end(p, token);
      });
    });
    // Every body is bounded: the microphone's messages, and nothing else takes one.
    const size_t payload_max = options.mic ? options.mic->options().max_message_bytes : 4096;
    server.set_payload_max_length(payload_max);
    server.set_error_handler([payload_max](const httplib::Request& req, httplib::Response& res) {
      if (res.body.empty())
        res.set_content(
            fmt::format("{} {}: {}\n", req.method, req.path,
                        res.status == 404   ? "not found (the live page serves /, /events and "
                                              "/mic/* only)"
                        : res.status == 413 ? fmt::format("a body over {} bytes", payload_max)
                                            : std::string("refused")),
            "text/plain");
    });
  }

  void stop() {
    {
      std::lock_guard<std::mutex> lock(mu);
      finished = true;
    }
    cv.notify_all();
    server.stop();
    if (thread.joinable()) thread.join();
  }
};

LiveServer::LiveServer(int port, std::string header_line, LiveServerOptions options)
    : s_(std::make_unique<State>()) {
  s_->header = std::move(header_line);
  s_->options = std::move(options);
  const std::string& host = s_->options.host;
  s_->page = exp::live_page_html();
  s_->routes();
  errno = 0;
  const int bound = port == 0 ? s_->server.bind_to_any_port(host)
                              : (s_->server.bind_to_port(host, port) ? port : -1);
  if (bound <= 0)
    throw InputError(fmt::format("stream --serve {}: cannot listen on {}:{}: {}", port, host, port,
                                 errno ? std::strerror(errno) : "refused"));
  if (!is_loopback_host(host))
    log::warn(
        "stream --serve: listening on {} (not this machine's loopback): whoever reaches it can "
        "watch the stream",
        host);
  s_->port = bound;
  s_->thread = std::thread([s = s_.get()] { s->server.listen_after_bind(); });
  // Until its loop runs: a stop() before that is lost, and the join would wait forever.
  for (int i = 0; i < 500 && !s_->server.is_running(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
}

LiveServer::~LiveServer() { s_->stop(); }

int LiveServer::port() const { return s_->port; }

void LiveServer::publish(const std::string& frame_line) {
  {
    std::lock_guard<std::mutex> lock(s_->mu);
    s_->queue_locked(sse("frame", frame_line));
  }
  s_->cv.notify_all();
}

void LiveServer::publish(const std::string& event, const std::string& data) {
  {
    std::lock_guard<std::mutex> lock(s_->mu);
    s_->queue_locked(sse(event, data));
  }
  s_->cv.notify_all();
}

void LiveServer::finish(const std::string& summary) {
  {
    std::lock_guard<std::mutex> lock(s_->mu);
    s_->queue_locked(sse("end", summary));
    s_->finished = true;
  }
  s_->cv.notify_all();
  // What the clients have not taken yet, for up to a second.
  for (int i = 0; i < 20; ++i) {
    {
      std::lock_guard<std::mutex> lock(s_->mu);
      bool left = false;
      for (const auto& c : s_->clients) left |= !c->dropped && !c->queue.empty();
      if (!left) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  s_->stop();
}

int LiveServer::clients() const {
  std::lock_guard<std::mutex> lock(s_->mu);
  int n = 0;
  for (const auto& c : s_->clients) n += !c->dropped;
  return n;
}

}  // namespace sa::app

// The live stream's own small HTTP server on 127.0.0.1 (`socialagent stream --serve PORT`):
//   GET /        the live page (experiments/live_page.h)
//   GET /events  Server-Sent Events: "header" (the stream's header line), then one "frame" event
//                per frame line from the moment the client joined, "end" when the stream has
//                written its files.
// One thread accepts and answers; publish() writes to every events client without blocking the
// rounds (a client that falls 8 MiB behind is dropped, with a warning).
#pragma once

#include <atomic>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace sa::app {

class LiveServer {
 public:
  // Listens on 127.0.0.1:port (0: a free port); throws InputError when it cannot.
  LiveServer(int port, std::string header_line);
  ~LiveServer();
  LiveServer(const LiveServer&) = delete;
  LiveServer& operator=(const LiveServer&) = delete;

  int port() const { return port_; }
  void publish(const std::string& frame_line);  // one "frame" event
  // Sends "end" (the clients close) and stops taking new ones.
  void finish(const std::string& summary = "{}");
  int clients() const;

 private:
  struct Client {
    int fd;
    std::string pending;  // bytes the socket did not take yet
  };
  void serve();
  void answer(int fd);
  void send_event(const std::string& event, const std::string& data);
  void flush(Client& c);

  int listen_fd_ = -1, port_ = 0;
  std::string header_, page_;
  std::atomic<bool> stop_{false};
  mutable std::mutex mu_;
  std::vector<Client> clients_;
  std::thread thread_;
};

}  // namespace sa::app

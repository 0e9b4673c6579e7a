// The live stream's small HTTP server (`socialagent stream --serve PORT`), on cpp-httplib
// (Debian's libcpp-httplib-dev):
//   GET /        the live page (experiments/live_page.h)
//   GET /events  Server-Sent Events: "header" (the stream's header line), then one "frame" event
//                per frame line from the moment the client joined, "end" when the stream has
//                written its files.
//   POST /mic/claim, /mic/audio, /mic/end   with --mic: a page's microphone (app/live_mic.h)
// Nothing else: no file is served, so no path from a request reaches the disk (anything else is
// 404). It listens on 127.0.0.1 unless told otherwise. /events refuses (403) a request whose
// Origin is not the page's own (http://127.0.0.1:PORT, http://localhost:PORT, http://HOST:PORT)
// or one allowed, and so do the microphone's requests; a request without one (curl, a tool) is
// taken. A request body over the microphone's message bound is refused (413). publish() queues to
// every events client without blocking the rounds (a client that falls 8 MiB behind is dropped,
// with a warning). At most 16 pages watch at once (the 17th gets 503): each holds a server thread,
// and the microphones' requests must always find one.
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace sa::app {

class MicInputs;

struct LiveServerOptions {
  std::string host = "127.0.0.1";  // the address it listens on (stream --host)
  // Origins whose pages may read /events besides the page's own (stream --allow-origin).
  std::vector<std::string> allow_origins;
  // The pages' microphones (stream --mic), or none: /mic/* answers 404. Must outlive the server.
  MicInputs* mic = nullptr;
};

// Whether `host` is this machine's loopback (127.0.0.0/8, localhost, ::1).
bool is_loopback_host(const std::string& host);

class LiveServer {
 public:
  // Listens on host:port (0: a free port); throws InputError when it cannot.
  LiveServer(int port, std::string header_line, LiveServerOptions options = {});
  ~LiveServer();
  LiveServer(const LiveServer&) = delete;
  LiveServer& operator=(const LiveServer&) = delete;

  int port() const;
  void publish(const std::string& frame_line);  // one "frame" event
  // Any other event (a round's signals: "round") to every client.
  void publish(const std::string& event, const std::string& data);
  // Sends "end" (the clients close), waits up to a second for them to take what is queued, and
  // stops the server.
  void finish(const std::string& summary = "{}");
  int clients() const;

 private:
  struct State;
  std::unique_ptr<State> s_;
};

}  // namespace sa::app

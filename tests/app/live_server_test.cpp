// The live page's server (app/live_server.h) through real HTTP on 127.0.0.1, no model: the
// events a client receives in order, and the requests it refuses.
#include "app/live_server.h"

#include <gtest/gtest.h>
#include <httplib.h>
#include <sys/socket.h>
#include <unistd.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <chrono>
#include <future>
#include <string>
#include <thread>

#include "core/errors.h"

namespace sa::app {
namespace {

// Waits until the server has `n` events clients (two seconds at most).
void wait_for_clients(const LiveServer& s, int n) {
  for (int i = 0; i < 200 && s.clients() < n; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
}

// One raw request's whole answer (the server closes or the second runs out).
std::string raw_request(int port, const std::string& bytes) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = htons(static_cast<uint16_t>(port));
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    ::close(fd);
    return "";
  }
  timeval tv{1, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  ::send(fd, bytes.data(), bytes.size(), MSG_NOSIGNAL);
  std::string out;
  char buf[4096];
  for (ssize_t n; (n = ::recv(fd, buf, sizeof buf, 0)) > 0;)
    out.append(buf, static_cast<size_t>(n));
  ::close(fd);
  return out;
}

TEST(LiveServer, EventsArriveInOrderAndEndWithTheStream) {
  LiveServer server(0, R"({"stream":1})");
  ASSERT_GT(server.port(), 0);
  std::promise<std::string> got;
  std::thread client([&] {
    httplib::Client c("127.0.0.1", server.port());
    c.set_read_timeout(5, 0);
    std::string body;
    c.Get("/events", [&](const char* data, size_t n) {
      body.append(data, n);
      return true;
    });
    got.set_value(body);
  });
  wait_for_clients(server, 1);
  ASSERT_EQ(server.clients(), 1);
  for (int f = 0; f < 3; ++f) server.publish(R"({"frame":)" + std::to_string(f) + "}");
  server.finish(R"({"frames":3})");
  client.join();
  EXPECT_EQ(got.get_future().get(),
            "event: header\ndata: {\"stream\":1}\n\n"
            "event: frame\ndata: {\"frame\":0}\n\n"
            "event: frame\ndata: {\"frame\":1}\n\n"
            "event: frame\ndata: {\"frame\":2}\n\n"
            "event: end\ndata: {\"frames\":3}\n\n");
}

TEST(LiveServer, ServesThePageAndRefusesTheRest) {
  LiveServer server(0, "{}");
  httplib::Client c("127.0.0.1", server.port());
  auto page = c.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("<html"), std::string::npos);
  EXPECT_EQ(c.Get("/favicon.ico")->status, 204);
  // No path from a request reaches the disk: a traversal, sent as is, is not found.
  const std::string passwd =
      raw_request(server.port(), "GET /../../etc/passwd HTTP/1.1\r\nHost: x\r\n\r\n");
  EXPECT_EQ(passwd.rfind("HTTP/1.1 404", 0), 0u) << passwd;
  EXPECT_EQ(passwd.find("root:"), std::string::npos);
  // Another site's page may not read the events; the page's own origin may.
  auto foreign = c.Get("/events", {{"Origin", "http://evil.example"}});
  ASSERT_TRUE(foreign);
  EXPECT_EQ(foreign->status, 403);
  EXPECT_NE(foreign->body.find("http://evil.example"), std::string::npos);
  EXPECT_EQ(server.clients(), 0);
  // A request that is not HTTP gets 400, and the server goes on.
  const std::string garbage = raw_request(server.port(), "NOT HTTP AT ALL\r\n\r\n");
  EXPECT_EQ(garbage.rfind("HTTP/1.1 400", 0), 0u) << garbage;
  EXPECT_EQ(c.Post("/events", "x", "text/plain")->status, 404);
  std::thread own([&] {
    httplib::Client o("127.0.0.1", server.port());
    o.Get("/events", {{"Origin", "http://127.0.0.1:" + std::to_string(server.port())}},
          [](const char*, size_t) { return true; });
  });
  wait_for_clients(server, 1);
  EXPECT_EQ(server.clients(), 1);
  server.finish();
  own.join();
}

TEST(LiveServer, AnAllowedOriginMayReadTheEvents) {
  LiveServerOptions o;
  o.allow_origins = {"http://lab.example:8000"};
  LiveServer server(0, "{}", o);
  httplib::Client c("127.0.0.1", server.port());
  EXPECT_EQ(c.Get("/events", {{"Origin", "http://other.example:8000"}})->status, 403);
  int status = 0;
  std::thread allowed([&] {
    httplib::Client a("127.0.0.1", server.port());
    auto r = a.Get("/events", {{"Origin", "http://lab.example:8000"}},
                   [](const char*, size_t) { return true; });
    status = r ? r->status : -1;
  });
  wait_for_clients(server, 1);
  EXPECT_EQ(server.clients(), 1);
  server.finish();
  allowed.join();
  EXPECT_EQ(status, 200);
  EXPECT_TRUE(is_loopback_host("127.0.0.1"));
  EXPECT_TRUE(is_loopback_host("localhost"));
  EXPECT_FALSE(is_loopback_host("0.0.0.0"));
  EXPECT_FALSE(is_loopback_host("192.168.1.20"));
}

// --host is the address it listens on (127.0.0.2: another loopback address, so the test's
// traffic stays on this machine).
TEST(LiveServer, ListensOnTheHostItIsGiven) {
  LiveServerOptions o;
  o.host = "127.0.0.2";
  LiveServer server(0, "{}", o);
  httplib::Client there("127.0.0.2", server.port());
  auto page = there.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  httplib::Client elsewhere("127.0.0.1", server.port());
  EXPECT_FALSE(elsewhere.Get("/"));
}

TEST(LiveServer, ATakenPortIsOneClearError) {
  LiveServer first(0, "{}");
  try {
    LiveServer second(first.port(), "{}");
    FAIL() << "a second server on the same port";
  } catch (const InputError& e) {
    EXPECT_NE(
        std::string(e.what()).find("cannot listen on 127.0.0.1:" + std::to_string(first.port())),
        std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace sa::app

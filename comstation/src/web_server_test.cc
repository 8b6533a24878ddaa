#include "saviour/comstation/web_server.h"

#include <gtest/gtest.h>

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <mutex>
#include <vector>

namespace saviour::comstation {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using nlohmann::json;

// Ports 18090-18093 (this helper's test range).
struct Fixture {
  explicit Fixture(WebServerOptions options = {}) : state(Options()) {
    options.web_root = SAVIOUR_WEB_ROOT;
    if (options.port == 8080) options.port = 18090;
    WebServer::Handlers handlers;
    handlers.hello = [this](bool allowed) { return state.Hello(allowed); };
    handlers.update = [this](Cursor* c) { return state.Update(c); };
    handlers.order = [this](const json& m) -> json {
      auto order = ParseOrder(m, state.robots());
      if (!order.ok()) return {{"ok", false}, {"error", order.status().message()}};
      ++orders;
      return {{"ok", true}};
    };
    handlers.log = [this](const std::string& line) {
      std::lock_guard<std::mutex> lock(log_mutex);
      log.push_back(line);
    };
    handlers.file = [](const std::string& path) -> std::optional<HttpFile> {
      if (path == "/state.json") return HttpFile{"application/json", "{}"};
      return std::nullopt;
    };
    auto started = WebServer::Start(options, handlers);
    EXPECT_TRUE(started.ok()) << started.status().message();
    if (started.ok()) server = std::move(started).value();
  }
  static StationStateOptions Options() {
    StationStateOptions o;
    o.robots = {"robot1", "robot2"};
    return o;
  }
  bool Logged(const std::string& text) {
    std::lock_guard<std::mutex> lock(log_mutex);
    for (const auto& line : log) {
      if (line.find(text) != std::string::npos) return true;
    }
    return false;
  }
  StationState state;
  std::mutex log_mutex;
  std::vector<std::string> log;
  std::unique_ptr<WebServer> server;
  int orders = 0;
};

std::pair<int, std::string> Get(uint16_t port, const std::string& target) {
  asio::io_context io;
  tcp::resolver resolver(io);
  beast::tcp_stream stream(io);
  stream.connect(resolver.resolve("127.0.0.1", std::to_string(port)));
  http::request<http::string_body> request(http::verb::get, target, 11);
  request.set(http::field::host, "127.0.0.1");
  http::write(stream, request);
  beast::flat_buffer buffer;
  http::response<http::string_body> response;
  http::read(stream, buffer, response);
  return {static_cast<int>(response.result_int()), response.body()};
}

struct Client {
  explicit Client(uint16_t port) : ws(io) {
    tcp::resolver resolver(io);
    asio::connect(ws.next_layer(), resolver.resolve("127.0.0.1", std::to_string(port)));
    ws.handshake("127.0.0.1", "/ws");
  }
  json Read() {
    beast::flat_buffer buffer;
    ws.read(buffer);
    return json::parse(beast::buffers_to_string(buffer.data()));
  }
  // Reads until a message of `type` arrives.
  json ReadType(const std::string& type) {
    for (int i = 0; i < 100; ++i) {
      json m = Read();
      if (m["type"] == type) return m;
    }
    return {};
  }
  void Send(const std::string& text) { ws.write(asio::buffer(text)); }
  asio::io_context io;
  websocket::stream<tcp::socket> ws;
};

TEST(WebServerTest, ServesThePageAndRefusesPathsOutsideIt) {
  Fixture f;
  ASSERT_TRUE(f.server);
  auto [status, body] = Get(f.server->port(), "/");
  EXPECT_EQ(status, 200);
  EXPECT_NE(body.find("<canvas"), std::string::npos);
  EXPECT_EQ(Get(f.server->port(), "/station.js").first, 200);
  EXPECT_EQ(Get(f.server->port(), "/../CMakeLists.txt").first, 404);
  EXPECT_EQ(Get(f.server->port(), "/photos/../../etc/passwd").first, 404);
  EXPECT_EQ(Get(f.server->port(), "/nothing-here").first, 404);
  EXPECT_EQ(Get(f.server->port(), "/state.json").second, "{}");
}

TEST(WebServerTest, WebSocketSaysHelloPushesUpdatesAndValidatesOrders) {
  Fixture f;
  ASSERT_TRUE(f.server);
  f.state.OnPose("robot1", Pose2{Vec2(1, 2), 0}, 1);
  Client client(f.server->port());
  json hello = client.Read();
  EXPECT_EQ(hello["type"], "hello");
  EXPECT_EQ(hello["orders_allowed"], true);
  json update = client.ReadType("update");
  EXPECT_EQ(update["robots"]["robot1"]["x"], 1.0);

  client.Send("{not json");
  json bad = client.ReadType("reply");
  EXPECT_EQ(bad["ok"], false);
  EXPECT_EQ(bad["error"], "not a JSON object");
  client.Send(R"({"id":7,"op":"goal","robot":"robot9","x":1,"y":2})");
  json unknown = client.ReadType("reply");
  EXPECT_EQ(unknown["id"], 7);
  EXPECT_EQ(unknown["ok"], false);
  EXPECT_NE(unknown["error"].get<std::string>().find("unknown robot"), std::string::npos);
  client.Send(R"({"id":8,"op":"goal","robot":"robot1","x":1,"y":2})");
  json good = client.ReadType("reply");
  EXPECT_EQ(good["id"], 8);
  EXPECT_EQ(good["ok"], true);
  EXPECT_EQ(f.orders, 1);
  EXPECT_GE(f.server->stats().bad_messages.load(), 2u);
}

TEST(WebServerTest, OtherAddressesNeedTheToken) {
  {
    WebServerOptions options;
    options.address = "0.0.0.0";
    options.port = 18091;
    Fixture f(options);
    ASSERT_TRUE(f.server);
    EXPECT_FALSE(f.server->orders_allowed());
    Client client(f.server->port());
    EXPECT_EQ(client.Read()["orders_allowed"], false);
    client.Send(R"({"id":1,"op":"stop","robot":"all"})");
    json reply = client.ReadType("reply");
    EXPECT_EQ(reply["ok"], false);
    EXPECT_NE(reply["error"].get<std::string>().find("--token"), std::string::npos);
    EXPECT_EQ(f.orders, 0);
  }
  WebServerOptions options;
  options.address = "0.0.0.0";
  options.port = 18092;
  options.token = "s3cret";
  Fixture f(options);
  ASSERT_TRUE(f.server);
  Client client(f.server->port());
  client.Read();
  client.Send(R"({"id":1,"op":"stop","robot":"all","token":"guess"})");
  EXPECT_EQ(client.ReadType("reply")["ok"], false);
  EXPECT_TRUE(f.Logged("order refused: wrong or missing token"));  // failed attempts are logged
  client.Send(R"({"id":2,"op":"stop","robot":"all","token":"s3cret"})");
  EXPECT_EQ(client.ReadType("reply")["ok"], true);
  EXPECT_EQ(f.orders, 1);
}

TEST(WebServerTest, StartErrorsAreClear) {
  WebServerOptions options;
  options.port = 18093;
  options.web_root = "/nonexistent";
  WebServer::Handlers handlers;
  handlers.hello = [](bool) { return json(); };
  handlers.update = [](Cursor*) { return json(); };
  handlers.order = [](const json&) { return json(); };
  auto missing = WebServer::Start(options, handlers);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("index.html"), std::string::npos);
  options.web_root = SAVIOUR_WEB_ROOT;
  options.address = "not-an-address";
  EXPECT_FALSE(WebServer::Start(options, handlers).ok());
  options.address = "127.0.0.1";
  auto first = WebServer::Start(options, handlers);
  ASSERT_TRUE(first.ok());
  auto second = WebServer::Start(options, handlers);  // same port
  ASSERT_FALSE(second.ok());
  EXPECT_NE(second.status().message().find("cannot listen"), std::string::npos);
}

}  // namespace
}  // namespace saviour::comstation

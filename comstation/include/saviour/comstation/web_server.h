// WebServer: the operator's web interface over HTTP and WebSocket (Boost.Beast), on one
// thread of its own. It serves the static page from web_root, saved victim photos from
// photos_dir and whatever `Handlers::file` answers (camera images, map exports, state), and
// pushes the station's state to every WebSocket client at push_rate_hz as deltas against that
// client's Cursor. A client that has not drained its last update gets none (backpressure), so
// a slow browser costs the station nothing.
//
// Access: orders (WebSocket messages) are accepted from loopback binds without a token; on
// any other address only with `token` set and carried in each order. Every message is
// validated by `Handlers::order`; malformed JSON gets an error reply and is logged.
// Start() and the destructor are called from one thread; handlers run on the server thread.
#ifndef SAVIOUR_COMSTATION_WEB_SERVER_H_
#define SAVIOUR_COMSTATION_WEB_SERVER_H_

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "saviour/comstation/station_state.h"
#include "saviour/dds/status.h"

namespace saviour::comstation {

struct WebServerOptions {
  std::string address = "127.0.0.1";
  uint16_t port = 8080;  // 0 = any free port
  std::string web_root;  // folder with index.html, station.js, station.css
  std::string photos_dir;
  std::string token;  // "" = none
  double push_rate_hz = 5.0;
};

struct HttpFile {
  std::string content_type;
  std::string body;
};

struct WebServerStats {
  std::atomic<uint64_t> http_requests{0};
  std::atomic<uint64_t> ws_clients{0};
  std::atomic<uint64_t> ws_messages_in{0};
  std::atomic<uint64_t> ws_updates_out{0};
  std::atomic<uint64_t> ws_bytes_out{0};
  std::atomic<uint64_t> bad_messages{0};
  std::atomic<uint64_t> updates_skipped{0};  // client still busy with the last one
};

class WebServer {
 public:
  struct Handlers {
    std::function<nlohmann::json(bool orders_allowed)> hello;
    std::function<nlohmann::json(Cursor*)> update;
    // Handles one validated-as-JSON message; returns the reply ({"ok": ..., "error": ...}).
    std::function<nlohmann::json(const nlohmann::json&)> order;
    // Dynamic GET targets (path without query), e.g. "/camera/robot1.jpg"; nullopt = 404.
    std::function<std::optional<HttpFile>(const std::string& path)> file;
    std::function<void(const std::string&)> log;
  };

  // Binds and starts serving. Errors: bad address, port in use, missing web_root/index.html.
  static Result<std::unique_ptr<WebServer>> Start(const WebServerOptions& options,
                                                  Handlers handlers);
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  uint16_t port() const;
  bool orders_allowed() const;
  const WebServerStats& stats() const;

  struct Impl;

 private:
  explicit WebServer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// True for 127.0.0.0/8, ::1 and "localhost".
bool IsLoopbackAddress(const std::string& address);
// The Content-Type for a file name's extension.
std::string ContentTypeFor(const std::string& name);
// True if `name` is a plain file name (letters, digits, '.', '-', '_'; no leading dot).
bool IsPlainFileName(const std::string& name);

}  // namespace saviour::comstation

#endif  // SAVIOUR_COMSTATION_WEB_SERVER_H_

#include "saviour/comstation/web_server.h"

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <deque>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

namespace saviour::comstation {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using nlohmann::json;

bool IsLoopbackAddress(const std::string& address) {
  if (address == "localhost") return true;
  boost::system::error_code ec;
  const auto a = asio::ip::make_address(address, ec);
  return !ec && a.is_loopback();
}

std::string ContentTypeFor(const std::string& name) {
  const std::string ext = std::filesystem::path(name).extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json") return "application/json";
  if (ext == ".png") return "image/png";
  if (ext == ".jpg" || ext == ".jpeg") return "image/jpeg";
  if (ext == ".svg") return "image/svg+xml";
  return "application/octet-stream";
}

bool IsPlainFileName(const std::string& name) {
  if (name.empty() || name[0] == '.' || name.size() > 200) return false;
  for (char c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '-' && c != '_') {
      return false;
    }
  }
  return true;
}

namespace {

std::optional<std::string> ReadWholeFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

struct WebServer::Impl {
  WebServerOptions options;
  Handlers handlers;
  WebServerStats stats;
  bool orders_allowed = false;
  asio::io_context io{1};
  tcp::acceptor acceptor{io};
  asio::steady_timer push_timer{io};
  std::thread thread;
  class WsSession;
  std::vector<std::weak_ptr<WsSession>> sessions;

  void Log(const std::string& line) {
    if (handlers.log) handlers.log(line);
  }

  class WsSession : public std::enable_shared_from_this<WsSession> {
   public:
    WsSession(Impl* impl, tcp::socket socket) : impl_(impl), ws_(std::move(socket)) {}
    void Run(http::request<http::string_body> request) {
      ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
      ws_.read_message_max(1 << 20);  // orders are small; bigger is an error
      ws_.async_accept(request, [self = shared_from_this()](beast::error_code ec) {
        if (ec) return;
        self->open_ = true;
        ++self->impl_->stats.ws_clients;
        self->Send(self->impl_->handlers.hello(self->impl_->orders_allowed).dump());
        self->Read();
      });
    }
    bool busy() const { return !queue_.empty() || !open_; }
    bool open() const { return open_; }
    Cursor& cursor() { return cursor_; }
    void Send(std::string text) {
      // A client that does not read its replies (a flood of orders) is dropped, not buffered.
      if (!open_) return;
      if (queue_.size() >= 256) {
        impl_->Log("websocket client not reading; closing it");
        open_ = false;  // the pending write fails and empties the queue
        beast::get_lowest_layer(ws_).close();
        return;
      }
      impl_->stats.ws_bytes_out += text.size();
      queue_.push_back(std::move(text));
      if (queue_.size() == 1) Write();
    }

   private:
    void Read() {
      ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, size_t) {
        if (ec) {
          self->open_ = false;
          if (ec != websocket::error::closed) {
            self->impl_->Log("websocket client gone: " + ec.message());
          }
          return;
        }
        const std::string text = beast::buffers_to_string(self->buffer_.data());
        self->buffer_.consume(self->buffer_.size());
        self->Handle(text);
        self->Read();
      });
    }
    void Handle(const std::string& text) {
      ++impl_->stats.ws_messages_in;
      json reply = {{"type", "reply"}};
      json message = json::parse(text, nullptr, /*allow_exceptions=*/false);
      if (message.is_discarded() || !message.is_object()) {
        ++impl_->stats.bad_messages;
        reply["ok"] = false;
        reply["error"] = "not a JSON object";
        impl_->Log("bad message from the browser: not a JSON object (" +
                   std::to_string(text.size()) + " bytes)");
        return Send(reply.dump());
      }
      if (message.contains("id")) reply["id"] = message["id"];
      if (!impl_->orders_allowed) {
        reply["ok"] = false;
        reply["error"] = "orders are disabled: the station is bound to " + impl_->options.address +
                         " without --token";
      } else if (!impl_->options.token.empty() &&
                 (!message.contains("token") || !message["token"].is_string() ||
                  message["token"].get<std::string>() != impl_->options.token)) {
        reply["ok"] = false;
        reply["error"] = "wrong or missing token";
      } else {
        json result = impl_->handlers.order(message);
        for (auto it = result.begin(); it != result.end(); ++it) reply[it.key()] = it.value();
      }
      if (!reply.value("ok", false)) {
        ++impl_->stats.bad_messages;
        impl_->Log("order refused: " + reply.value("error", std::string("?")));
      }
      Send(reply.dump());
    }
    void Write() {
      ws_.text(true);
      ws_.async_write(asio::buffer(queue_.front()),
                      [self = shared_from_this()](beast::error_code ec, size_t) {
                        if (ec) {
                          self->open_ = false;
                          self->queue_.clear();
                          return;
                        }
                        self->queue_.pop_front();
                        if (!self->queue_.empty()) self->Write();
                      });
    }
    Impl* impl_;
    websocket::stream<beast::tcp_stream> ws_;
    beast::flat_buffer buffer_;
    std::deque<std::string> queue_;
    Cursor cursor_;
    bool open_ = false;
  };

  class HttpSession : public std::enable_shared_from_this<HttpSession> {
   public:
    HttpSession(Impl* impl, tcp::socket socket) : impl_(impl), stream_(std::move(socket)) {}
    void Read() {
      request_ = {};
      stream_.expires_after(std::chrono::seconds(30));
      http::async_read(stream_, buffer_, request_,
                       [self = shared_from_this()](beast::error_code ec, size_t) {
                         if (ec) return;  // closed, timed out or malformed: drop it
                         self->Handle();
                       });
    }

   private:
    void Handle() {
      ++impl_->stats.http_requests;
      if (websocket::is_upgrade(request_)) {
        if (request_.target() != "/ws")
          return Respond(http::status::not_found, "text/plain", "no such socket\n");
        stream_.expires_never();
        auto session = std::make_shared<WsSession>(impl_, stream_.release_socket());
        impl_->sessions.push_back(session);
        session->Run(std::move(request_));
        return;
      }
      if (request_.method() != http::verb::get && request_.method() != http::verb::head) {
        return Respond(http::status::method_not_allowed, "text/plain", "GET only\n");
      }
      std::string path(request_.target());
      if (auto q = path.find('?'); q != std::string::npos) path.resize(q);
      if (path == "/") path = "/index.html";
      std::optional<HttpFile> file;
      const std::string photos = "/photos/";
      if (path.rfind(photos, 0) == 0) {
        const std::string name = path.substr(photos.size());
        if (IsPlainFileName(name) && !impl_->options.photos_dir.empty()) {
          if (auto body = ReadWholeFile(std::filesystem::path(impl_->options.photos_dir) / name)) {
            file = HttpFile{ContentTypeFor(name), std::move(*body)};
          }
        }
      } else if (path.size() > 1 && IsPlainFileName(path.substr(1))) {
        if (auto body =
                ReadWholeFile(std::filesystem::path(impl_->options.web_root) / path.substr(1))) {
          file = HttpFile{ContentTypeFor(path), std::move(*body)};
        }
      }
      if (!file && impl_->handlers.file) file = impl_->handlers.file(path);
      if (!file) return Respond(http::status::not_found, "text/plain", "not found\n");
      Respond(http::status::ok, file->content_type, std::move(file->body));
    }
    void Respond(http::status status, const std::string& type, std::string body) {
      auto response =
          std::make_shared<http::response<http::string_body>>(status, request_.version());
      response->set(http::field::server, "saviour-station");
      response->set(http::field::content_type, type);
      response->set(http::field::cache_control, "no-store");
      response->keep_alive(request_.keep_alive());
      if (request_.method() != http::verb::head) response->body() = std::move(body);
      response->prepare_payload();
      http::async_write(stream_, *response,
                        [self = shared_from_this(), response](beast::error_code ec, size_t) {
                          if (ec) return;
                          if (!response->keep_alive()) {
                            beast::error_code ignored;
                            self->stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
                            return;
                          }
                          self->Read();
                        });
    }
    Impl* impl_;
    beast::tcp_stream stream_;
    beast::flat_buffer buffer_;
    http::request<http::string_body> request_;
  };

  void Accept() {
    acceptor.async_accept([this](beast::error_code ec, tcp::socket socket) {
      if (ec) {
        if (ec != asio::error::operation_aborted) {
          Log("accept failed: " + ec.message());
          Accept();
        }
        return;
      }
      std::make_shared<HttpSession>(this, std::move(socket))->Read();
      Accept();
    });
  }

  void SchedulePush() {
    const auto period =
        std::chrono::microseconds(static_cast<int64_t>(1e6 / std::max(0.1, options.push_rate_hz)));
    push_timer.expires_after(period);
    push_timer.async_wait([this](beast::error_code ec) {
      if (ec) return;
      Push();
      SchedulePush();
    });
  }

  void Push() {
    std::vector<std::weak_ptr<WsSession>> alive;
    for (auto& weak : sessions) {
      auto s = weak.lock();
      if (!s) continue;
      alive.push_back(weak);
      if (!s->open()) continue;
      if (s->busy()) {
        ++stats.updates_skipped;
        continue;
      }
      json update = handlers.update(&s->cursor());
      if (update.is_null()) continue;
      ++stats.ws_updates_out;
      s->Send(update.dump());
    }
    sessions.swap(alive);
  }
};

Result<std::unique_ptr<WebServer>> WebServer::Start(const WebServerOptions& options,
                                                    Handlers handlers) {
  if (!handlers.hello || !handlers.update || !handlers.order) {
    return Status::Error("web server: hello, update and order handlers are required");
  }
  if (!std::filesystem::exists(std::filesystem::path(options.web_root) / "index.html")) {
    return Status::Error("web server: no index.html in '" + options.web_root + "'");
  }
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  impl->handlers = std::move(handlers);
  impl->orders_allowed = IsLoopbackAddress(options.address) || !options.token.empty();
  boost::system::error_code ec;
  const std::string address = options.address == "localhost" ? "127.0.0.1" : options.address;
  const auto ip = asio::ip::make_address(address, ec);
  if (ec)
    return Status::Error("web server: bad address '" + options.address + "': " + ec.message());
  const tcp::endpoint endpoint(ip, options.port);
  impl->acceptor.open(endpoint.protocol(), ec);
  if (!ec) impl->acceptor.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) impl->acceptor.bind(endpoint, ec);
  if (!ec) impl->acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) {
    return Status::Error("web server: cannot listen on " + options.address + ":" +
                         std::to_string(options.port) + ": " + ec.message());
  }
  Impl* raw = impl.get();
  raw->Accept();
  raw->SchedulePush();
  raw->thread = std::thread([raw] { raw->io.run(); });
  return std::unique_ptr<WebServer>(new WebServer(std::move(impl)));
}

WebServer::WebServer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

WebServer::~WebServer() {
  impl_->io.stop();
  if (impl_->thread.joinable()) impl_->thread.join();
}

uint16_t WebServer::port() const { return impl_->acceptor.local_endpoint().port(); }
bool WebServer::orders_allowed() const { return impl_->orders_allowed; }
const WebServerStats& WebServer::stats() const { return impl_->stats; }

}  // namespace saviour::comstation

#include "live/live_server.hpp"

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include <atomic>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <mutex>
#include <set>
#include <thread>

#include <fmt/format.h>

#include "common/error.hpp"
#include "live/live_state.hpp"
#include "live/page_assets.hpp"
#include "live/token.hpp"
#include "runfolder/file_names.hpp"

namespace helmcal::live {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using tcp = asio::ip::tcp;
using nlohmann::json;

namespace {

std::string dump(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

// A name under figures/ that cannot leave the folder.
bool plain_svg_name(const std::string& name) {
  if (name.empty() || name.size() > 100 || name.find("..") != std::string::npos) return false;
  for (char c : name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) return false;
  }
  return name.size() > 4 && name.substr(name.size() - 4) == ".svg";
}

std::optional<std::string> read_whole(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return std::nullopt;
  return std::string(std::istreambuf_iterator<char>(in), {});
}

class Session;
}  // namespace

struct LiveServer::Impl {
  ServerOptions options;
  asio::io_context io;
  tcp::acceptor acceptor{io};
  std::thread thread;
  LiveState state;
  std::set<std::shared_ptr<Session>> clients;

  std::mutex inbox_mutex;
  std::deque<json> inbox;
  bool drain_posted = false;

  std::atomic<long> events{0}, inbox_dropped{0}, client_dropped{0}, n_clients{0};
  std::atomic<long> unsent{0};   // events in the inbox plus messages in the clients' queues

  void accept();
  void drain();
  void deliver(json event);
};

namespace {

class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(tcp::socket socket, LiveServer::Impl& server) : stream_(std::move(socket)), server_(server) {}

  void start() { read_request(); }

  // The server's thread: queue one SSE message, or lose it when this client is too far behind.
  void enqueue(const std::shared_ptr<const std::string>& message) {
    if (queue_.size() >= server_.options.client_queue) {
      ++server_.client_dropped;
      return;
    }
    queue_.push_back(message);
    ++server_.unsent;
    if (!writing_) write_next();
  }

  void close() {
    beast::error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_both, ec);
    stream_.socket().close(ec);
  }

 private:
  void read_request() {
    parser_.emplace();
    parser_->body_limit(16 * 1024);
    parser_->header_limit(8 * 1024);
    stream_.expires_after(std::chrono::seconds(15));
    http::async_read(stream_, buffer_, *parser_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) return self->close();
      self->handle(self->parser_->release());
    });
  }

  void handle(const http::request<http::string_body>& req) {
    std::string target(req.target());
    const std::string path = target.substr(0, target.find('?'));
    const bool get = req.method() == http::verb::get;
    if (get && path == "/") return send(http::status::ok, "text/html; charset=utf-8", page_html());
    if (get && path == "/page.css") return send(http::status::ok, "text/css; charset=utf-8", page_css());
    if (get && path == "/page.js") return send(http::status::ok, "text/javascript; charset=utf-8", page_js());
    if (get && path == "/state") return send(http::status::ok, "application/json", dump(server_.state.snapshot()));
    if (get && path == "/events") return start_events();
    if (path == "/control") {
      if (req.method() != http::verb::post) return send_json(http::status::method_not_allowed, "use POST");
      return control(req);
    }
    if (get && path.rfind("/run/", 0) == 0) return run_file(path.substr(5));
    send_json(http::status::not_found, "no such page: " + path);
  }

  void control(const http::request<http::string_body>& req) {
    const auto header = req.find("X-Helmcal-Token");
    const std::string given = header == req.end() ? "" : std::string(header->value());
    if (!token_matches(server_.options.token, given)) {
      return send_json(http::status::forbidden, "control needs the header X-Helmcal-Token with the run's token");
    }
    std::string action;
    try {
      action = json::parse(req.body()).at("action").get<std::string>();
    } catch (const std::exception&) {
      return send_json(http::status::bad_request, R"(the body must be JSON {"action": "pause"|"resume"|"abort"|"confirm"})");
    }
    if (action != "pause" && action != "resume" && action != "abort" && action != "confirm") {
      return send_json(http::status::bad_request, "unknown action '" + action + "': pause, resume, abort or confirm");
    }
    if (!server_.options.control) return send_json(http::status::conflict, "this view is read-only (helmcal serve)");
    const ControlResult r = server_.options.control(action);
    send_json(static_cast<http::status>(r.status), r.message);
  }

  void run_file(const std::string& name) {
    namespace fs = std::filesystem;
    const fs::path dir(server_.state.snapshot().value("run_dir", std::string()));
    std::optional<std::string> body;
    std::string type = "text/html; charset=utf-8";
    if (name == runfolder::kReportFileName) {
      body = read_whole(dir / runfolder::kReportFileName);
    } else if (name.rfind("figures/", 0) == 0 && plain_svg_name(name.substr(8))) {
      body = read_whole(dir / "figures" / name.substr(8));
      type = "image/svg+xml";
    }
    if (!body) return send_json(http::status::not_found, "no " + name + " in the run folder (yet)");
    send(http::status::ok, type, std::move(*body));
  }

  void send_json(http::status status, const std::string& message) {
    send(status, "application/json", dump(json{{"ok", status == http::status::ok}, {"message", message}}));
  }

  void send(http::status status, const std::string& type, std::string body) {
    auto res = std::make_shared<http::response<http::string_body>>(status, 11);
    res->set(http::field::content_type, type);
    res->set(http::field::cache_control, "no-store");
    res->keep_alive(false);
    res->body() = std::move(body);
    res->prepare_payload();
    http::async_write(stream_, *res, [self = shared_from_this(), res](beast::error_code, std::size_t) { self->close(); });
  }

  void start_events() {
    if (server_.clients.size() >= server_.options.max_clients) {
      return send_json(http::status::service_unavailable, "too many event streams open: close a tab");
    }
    stream_.expires_never();
    server_.clients.insert(shared_from_this());
    server_.n_clients = static_cast<long>(server_.clients.size());
    auto header = std::make_shared<const std::string>(
        "HTTP/1.1 200 OK\r\nContent-Type: text/event-stream\r\nCache-Control: no-store\r\n"
        "Connection: keep-alive\r\n\r\nretry: 1000\n\n");
    enqueue(header);
    json snap = server_.state.snapshot();
    snap["type"] = "snapshot";
    enqueue(std::make_shared<const std::string>(fmt::format("data: {}\n\n", dump(snap))));
    watch_for_close();
  }

  // An event stream sends nothing up: a read that ends means the browser went away.
  void watch_for_close() {
    stream_.async_read_some(asio::buffer(sink_), [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) return self->drop();
      self->watch_for_close();
    });
  }

  void write_next() {
    writing_ = true;
    auto message = queue_.front();   // kept alive by the handler even if drop() clears the queue
    asio::async_write(stream_, asio::buffer(*message), [self = shared_from_this(), message](beast::error_code ec, std::size_t) {
      if (self->queue_.empty()) return;   // dropped meanwhile
      self->queue_.pop_front();
      --self->server_.unsent;
      if (ec) return self->drop();
      if (self->queue_.empty()) {
        self->writing_ = false;
      } else {
        self->write_next();
      }
    });
  }

  void drop() {
    server_.unsent -= static_cast<long>(queue_.size());
    queue_.clear();
    server_.clients.erase(shared_from_this());
    server_.n_clients = static_cast<long>(server_.clients.size());
    close();
  }

  beast::tcp_stream stream_;
  LiveServer::Impl& server_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  std::deque<std::shared_ptr<const std::string>> queue_;
  bool writing_ = false;
  char sink_[256];
};

}  // namespace

void LiveServer::Impl::accept() {
  acceptor.async_accept([this](beast::error_code ec, tcp::socket socket) {
    if (ec == asio::error::operation_aborted) return;
    if (!ec) std::make_shared<Session>(std::move(socket), *this)->start();
    accept();
  });
}

void LiveServer::Impl::drain() {
  std::deque<json> batch;
  {
    std::lock_guard<std::mutex> lock(inbox_mutex);
    batch.swap(inbox);
    drain_posted = false;
  }
  for (json& e : batch) {
    deliver(std::move(e));
    --unsent;
  }
}

void LiveServer::Impl::deliver(json event) {
  const json numbered = state.apply(std::move(event));
  ++events;
  auto message = std::make_shared<const std::string>(fmt::format("id: {}\ndata: {}\n\n", numbered["seq"].get<long>(), dump(numbered)));
  // A copy: a client that fails while queueing leaves the set.
  const auto targets = clients;
  for (const auto& c : targets) c->enqueue(message);
  if (options.derive) {
    if (auto extra = options.derive(numbered)) deliver(std::move(*extra));
  }
}

LiveServer::LiveServer(ServerOptions options) : impl_(std::make_unique<Impl>()) {
  impl_->options = std::move(options);
  beast::error_code ec;
  const auto address = asio::ip::make_address(impl_->options.host, ec);
  if (ec) {
    throw InputError(fmt::format("--live {}:{}: '{}' is not an IP address: give one, e.g. 127.0.0.1:8080",
                                 impl_->options.host, impl_->options.port, impl_->options.host));
  }
  const tcp::endpoint endpoint(address, impl_->options.port);
  impl_->acceptor.open(endpoint.protocol(), ec);
  if (!ec) impl_->acceptor.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) impl_->acceptor.bind(endpoint, ec);
  if (!ec) impl_->acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) {
    throw InputError(fmt::format("--live {}:{}: cannot listen there ({}): pick another port, or 0 for a free one",
                                 impl_->options.host, impl_->options.port, ec.message()));
  }
  if (!impl_->options.run_dir.empty()) impl_->state.apply({{"type", "state"}, {"run_dir", impl_->options.run_dir}});
  impl_->accept();
  impl_->thread = std::thread([this] { impl_->io.run(); });
}

LiveServer::~LiveServer() {
  asio::post(impl_->io, [this] {
    beast::error_code ec;
    impl_->acceptor.close(ec);
    for (const auto& c : impl_->clients) c->close();
    impl_->clients.clear();
    impl_->io.stop();
  });
  if (impl_->thread.joinable()) impl_->thread.join();
}

unsigned short LiveServer::port() const { return impl_->acceptor.local_endpoint().port(); }
const std::string& LiveServer::host() const { return impl_->options.host; }

std::string LiveServer::url() const {
  const std::string host = impl_->options.host.find(':') != std::string::npos ? "[" + impl_->options.host + "]"
                                                                             : impl_->options.host;
  return fmt::format("http://{}:{}/?token={}", host, port(), impl_->options.token);
}

void LiveServer::publish(json event) {
  {
    std::lock_guard<std::mutex> lock(impl_->inbox_mutex);
    if (impl_->inbox.size() >= impl_->options.inbox) {
      ++impl_->inbox_dropped;
      return;
    }
    impl_->inbox.push_back(std::move(event));
    ++impl_->unsent;
    if (impl_->drain_posted) return;
    impl_->drain_posted = true;
  }
  asio::post(impl_->io, [this] { impl_->drain(); });
}

void LiveServer::flush(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (impl_->unsent.load() > 0 && std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

void LiveServer::post(std::function<void()> task) { asio::post(impl_->io, std::move(task)); }

ServerStats LiveServer::stats() const {
  return {impl_->events.load(), impl_->inbox_dropped.load(), impl_->client_dropped.load(), impl_->n_clients.load()};
}

}  // namespace helmcal::live

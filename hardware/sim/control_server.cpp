#include "hardware/sim/control_server.hpp"

// Boost 1.74 asio/awaitable.hpp uses std::exchange without including <utility> (C++20, GCC 12).
#include <utility>

#include <boost/asio.hpp>

#include <list>
#include <mutex>
#include <thread>

#include "common/error.hpp"

namespace helmcal::sim {

namespace asio = boost::asio;
using asio::ip::tcp;

namespace {
// Longer request lines are refused and the connection dropped: no command comes near this.
constexpr std::size_t kMaxLineBytes = 4096;
}  // namespace

struct ControlServer::Impl {
  Handler handler;
  std::string host;
  int requested_port;
  asio::io_context io;
  std::unique_ptr<tcp::acceptor> acceptor;
  std::thread thread;
  int bound_port = 0;
  bool running = false;
  std::mutex sessions_mutex;
  std::list<std::weak_ptr<tcp::socket>> sessions;

  struct Session : std::enable_shared_from_this<Session> {
    Impl& owner;
    std::shared_ptr<tcp::socket> socket;
    asio::streambuf buffer{kMaxLineBytes};
    std::string reply;
    Session(Impl& o, std::shared_ptr<tcp::socket> s) : owner(o), socket(std::move(s)) {}

    void read_next() {
      auto self = shared_from_this();
      asio::async_read_until(*socket, buffer, '\n', [self](boost::system::error_code ec, std::size_t n) {
        if (ec) {
          // Over-long line (not_found with a full buffer), peer closed, or the server stopped.
          boost::system::error_code ignored;
          self->socket->close(ignored);
          return;
        }
        std::string line(asio::buffers_begin(self->buffer.data()),
                         asio::buffers_begin(self->buffer.data()) + static_cast<std::ptrdiff_t>(n));
        self->buffer.consume(n);
        while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
        try {
          self->reply = self->owner.handler(line);
        } catch (const std::exception& e) {
          self->reply = std::string("error ") + e.what();
        }
        // One reply is one line, whatever the handler produced.
        for (char& c : self->reply) {
          if (c == '\n' || c == '\r') c = ' ';
        }
        self->reply += '\n';
        asio::async_write(*self->socket, asio::buffer(self->reply),
                          [self](boost::system::error_code wec, std::size_t) {
                            if (!wec) self->read_next();
                          });
      });
    }
  };

  void accept_next() {
    auto socket = std::make_shared<tcp::socket>(io);
    acceptor->async_accept(*socket, [this, socket](boost::system::error_code ec) {
      if (ec) return;  // acceptor closed
      {
        std::lock_guard lock(sessions_mutex);
        sessions.remove_if([](const auto& w) { return w.expired(); });
        sessions.push_back(socket);
      }
      std::make_shared<Session>(*this, socket)->read_next();
      accept_next();
    });
  }
};

ControlServer::ControlServer(Handler handler, std::string host, int port)
    : impl_(std::make_unique<Impl>()) {
  impl_->handler = std::move(handler);
  impl_->host = std::move(host);
  impl_->requested_port = port;
}

ControlServer::~ControlServer() { stop(); }

void ControlServer::start() {
  if (impl_->running) return;
  boost::system::error_code ec;
  const auto address = asio::ip::make_address(impl_->host, ec);
  if (ec) {
    throw InputError("simulation control: '" + impl_->host + "' is not an IP address; give e.g. 127.0.0.1");
  }
  const tcp::endpoint where(address, static_cast<unsigned short>(impl_->requested_port));
  impl_->acceptor = std::make_unique<tcp::acceptor>(impl_->io);
  impl_->acceptor->open(where.protocol(), ec);
  if (!ec) impl_->acceptor->set_option(tcp::acceptor::reuse_address(true), ec);
  if (!ec) impl_->acceptor->bind(where, ec);
  if (!ec) impl_->acceptor->listen(asio::socket_base::max_listen_connections, ec);
  if (ec) {
    throw JobError("simulation control: cannot listen on " + impl_->host + ":" +
                   std::to_string(impl_->requested_port) + " (" + ec.message() +
                   "); choose another port or stop the process that holds it");
  }
  impl_->bound_port = impl_->acceptor->local_endpoint().port();
  impl_->accept_next();
  impl_->running = true;
  impl_->thread = std::thread([this] { impl_->io.run(); });
}

void ControlServer::stop() {
  if (!impl_ || !impl_->running) return;
  asio::post(impl_->io, [this] {
    boost::system::error_code ignored;
    impl_->acceptor->close(ignored);
    std::lock_guard lock(impl_->sessions_mutex);
    for (auto& w : impl_->sessions) {
      if (auto s = w.lock()) s->close(ignored);
    }
  });
  if (impl_->thread.joinable()) impl_->thread.join();
  impl_->running = false;
}

int ControlServer::port() const { return impl_->bound_port; }
std::string ControlServer::host() const { return impl_->host; }
std::string ControlServer::endpoint() const {
  return "tcp://" + impl_->host + ":" + std::to_string(impl_->bound_port);
}

}  // namespace helmcal::sim

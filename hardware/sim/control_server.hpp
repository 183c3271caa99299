#pragma once
// The simulation control channel: a line protocol on a TCP port (docs/simulation.md). One
// request line in, one reply line out ("ok ..." or "error ..."). The server only frames lines;
// what a line means is the handler's business (control_protocol.hpp), so the server can be
// tested alone. Binds to loopback unless told otherwise: it can turn the fixture and inject
// faults, which nobody outside this machine should do.
#include <functional>
#include <memory>
#include <string>
#include <string_view>

namespace helmcal::sim {

class ControlServer {
 public:
  using Handler = std::function<std::string(std::string_view line)>;

  explicit ControlServer(Handler handler, std::string host = "127.0.0.1", int port = 0);
  ~ControlServer();
  ControlServer(const ControlServer&) = delete;
  ControlServer& operator=(const ControlServer&) = delete;

  // Binds and starts serving on a thread of its own. Throws JobError if the address is taken.
  void start();
  // Closes the listener and every connection; joins the thread. Idempotent.
  void stop();
  int port() const;
  std::string host() const;
  std::string endpoint() const;  // "tcp://127.0.0.1:PORT"

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace helmcal::sim

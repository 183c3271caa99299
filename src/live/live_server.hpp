#pragma once
// The live view's HTTP server: Boost.Beast on one Asio thread of its own.
//
//   GET  /          the page (page.html, page.css, page.js, embedded in the binary)
//   GET  /state     the JSON snapshot (live_state.hpp)
//   GET  /events    Server-Sent Events: a "snapshot" first, then one JSON object per event
//   POST /control   {"action": "pause"|"resume"|"abort"|"confirm"} with X-Helmcal-Token: 403
//                   without the right token, and nothing changes
//   GET  /run/report.html, /run/figures/NAME.svg   the run's report, once it exists
//
// publish() is the only call the sequencer's side makes: it moves the event into a bounded inbox
// under a short lock and wakes the server's thread; it never waits on a client. Each client has a
// bounded queue of its own: a client that stops reading loses events (counted), nobody else does.
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace helmcal::live {

struct ControlResult {
  int status = 200;          // 200 done, 409 not possible now (no prompt to confirm, not paused)
  std::string message;
};
// Called on the server's thread with a checked action; must not block.
using ControlHandler = std::function<ControlResult(const std::string& action)>;
// Called on the server's thread for each event delivered; an event it returns is delivered after
// it (the preview calibration after a sweep's end).
using EventDeriver = std::function<std::optional<nlohmann::json>(const nlohmann::json& event)>;

struct ServerOptions {
  std::string host = "127.0.0.1";
  unsigned short port = 0;            // 0: a free port
  std::string token;                  // required for POST /control
  std::string run_dir;                // where /run/report.html comes from (or a later event's "run_dir")
  ControlHandler control;             // empty: the view is read-only (409)
  EventDeriver derive;
  std::size_t client_queue = 512;     // events queued per client before it loses some
  std::size_t inbox = 8192;           // events queued for the server's thread
  std::size_t max_clients = 16;       // event streams at once
};

struct ServerStats {
  long events = 0;                    // delivered to the model
  long inbox_dropped = 0;             // lost before the model (the server's thread fell behind)
  long client_dropped = 0;            // lost by slow clients, summed
  long clients = 0;                   // event streams open now
};

class LiveServer {
 public:
  // Binds at once (so the URL is known) and starts the thread. Throws InputError for an address
  // that is not an IP address or cannot be bound.
  explicit LiveServer(ServerOptions options);
  ~LiveServer();
  LiveServer(const LiveServer&) = delete;
  LiveServer& operator=(const LiveServer&) = delete;

  unsigned short port() const;
  const std::string& host() const;
  // http://HOST:PORT/?token=TOKEN
  std::string url() const;

  // Thread-safe and never blocking on I/O.
  void publish(nlohmann::json event);

  // Waits until every published event has been written to every client that still reads, or
  // `timeout` passed (the end of a run: the page should see "done" before the process goes).
  void flush(std::chrono::milliseconds timeout);
  // Runs `task` on the server's thread (a follower's timer, a test's probe).
  void post(std::function<void()> task);

  ServerStats stats() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace helmcal::live

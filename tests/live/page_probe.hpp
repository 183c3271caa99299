#pragma once
// What the live page's document holds once it has drawn, read from a real headless Chromium
// through its DevTools protocol on a pipe (--remote-debugging-pipe: the browser reads commands on
// fd 3 and writes replies on fd 4, each a JSON text ended by a NUL). A screenshot shows the
// pixels; this tells the text (a map's title, a legend) that pixels cannot. The page's event
// stream never ends, so --dump-dom (taken at the load event, often before the first event) cannot.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

namespace helmcal::test {

class PageProbe {
 public:
  // Starts Chromium headless on a new profile under `dir`, its output in `log`.
  PageProbe(const std::filesystem::path& dir, const std::filesystem::path& log) {
    int to_browser[2], from_browser[2];
    if (::pipe(to_browser) != 0 || ::pipe(from_browser) != 0) return;
    const std::string profile = "--user-data-dir=" + (dir / "probe-profile").string();
    pid_ = ::fork();
    if (pid_ == 0) {
      // fds 3 and 4 are the protocol's; the pipe ends are moved clear of them first.
      const int in = ::fcntl(to_browser[0], F_DUPFD, 10), out = ::fcntl(from_browser[1], F_DUPFD, 10);
      ::dup2(in, 3);
      ::dup2(out, 4);
      const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(fd, 1);
      ::dup2(fd, 2);
      for (int k = 5; k < 1024; ++k) ::close(k);
      ::setenv("HOME", dir.c_str(), 1);
      ::execl("/usr/bin/chromium", "chromium", "--headless", "--no-sandbox", "--disable-gpu",
              "--disable-background-networking", "--disable-component-update", "--disable-sync", "--disable-quic",
              "--no-first-run", "--window-size=1280,1000", "--remote-debugging-pipe", profile.c_str(), "about:blank",
              static_cast<char*>(nullptr));
      ::_exit(127);
    }
    ::close(to_browser[0]);
    ::close(from_browser[1]);
    out_ = to_browser[1];
    in_ = from_browser[0];
    // Not into the test's other children; a browser gone makes a write fail, not the test die.
    ::fcntl(out_, F_SETFD, FD_CLOEXEC);
    ::fcntl(in_, F_SETFD, FD_CLOEXEC);
    ::signal(SIGPIPE, SIG_IGN);
  }
  ~PageProbe() {
    if (pid_ <= 0) return;
    send("Browser.close", nlohmann::json::object(), "");
    for (int i = 0; i < 50 && ::waitpid(pid_, nullptr, WNOHANG) == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (::waitpid(pid_, nullptr, WNOHANG) == 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    ::close(out_);
    ::close(in_);
  }
  PageProbe(const PageProbe&) = delete;
  PageProbe& operator=(const PageProbe&) = delete;

  // Opens `url` in a new tab; false when the browser did not answer.
  bool open(const std::string& url) {
    const auto target = call("Target.createTarget", {{"url", url}}, "");
    if (!target) return false;
    const auto session = call("Target.attachToTarget", {{"targetId", (*target)["targetId"]}, {"flatten", true}}, "");
    if (!session) return false;
    session_ = (*session)["sessionId"].get<std::string>();
    return true;
  }

  // `expression`'s value in the page (JSON-able), evaluated again every 200 ms until `done` says
  // it is the one awaited or `timeout` passed; the last value either way (null with no answer).
  template <typename Done>
  nlohmann::json evaluate_until(const std::string& expression, Done done, std::chrono::milliseconds timeout) {
    nlohmann::json value;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    do {
      const auto r = call("Runtime.evaluate", {{"expression", expression}, {"returnByValue", true}}, session_);
      value = r && r->contains("result") ? (*r)["result"].value("value", nlohmann::json()) : nlohmann::json();
      if (done(value)) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    } while (std::chrono::steady_clock::now() < deadline);
    return value;
  }

 private:
  long send(const std::string& method, const nlohmann::json& params, const std::string& session) {
    nlohmann::json m{{"id", ++id_}, {"method", method}, {"params", params}};
    if (!session.empty()) m["sessionId"] = session;
    const std::string text = m.dump() + std::string(1, '\0');
    for (std::size_t sent = 0; sent < text.size();) {
      const ssize_t n = ::write(out_, text.data() + sent, text.size() - sent);
      if (n <= 0) return -1;
      sent += static_cast<std::size_t>(n);
    }
    return id_;
  }
  // The reply's "result" to the command sent; events and other replies are passed over.
  std::optional<nlohmann::json> call(const std::string& method, const nlohmann::json& params, const std::string& session) {
    if (pid_ <= 0) return std::nullopt;
    const long id = send(method, params, session);
    if (id < 0) return std::nullopt;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (std::chrono::steady_clock::now() < deadline) {
      for (auto nul = buffer_.find('\0'); nul != std::string::npos; nul = buffer_.find('\0')) {
        const nlohmann::json reply = nlohmann::json::parse(buffer_.substr(0, nul), nullptr, false);
        buffer_.erase(0, nul + 1);
        if (reply.is_object() && reply.value("id", -1L) == id) {
          if (!reply.contains("result")) return std::nullopt;
          return reply["result"];
        }
      }
      pollfd p{in_, POLLIN, 0};
      if (::poll(&p, 1, 1000) <= 0) continue;
      char chunk[65536];
      const ssize_t n = ::read(in_, chunk, sizeof chunk);
      if (n <= 0) return std::nullopt;
      buffer_.append(chunk, static_cast<std::size_t>(n));
    }
    return std::nullopt;
  }

  pid_t pid_ = -1;
  int out_ = -1, in_ = -1;
  long id_ = 0;
  std::string buffer_, session_;
};

// The page's coverage maps, sensor readings and state badge, as page.js left them.
inline const char* kCoverageMapsExpression = R"js(JSON.stringify({
  state: document.getElementById('state').textContent,
  maps: [...document.querySelectorAll('#coverage-maps .coverage-map')].map((m) => {
    const title = m.querySelector('.map-title');
    return { title: title.textContent, title_shown: title.offsetHeight > 0, canvases: m.querySelectorAll('canvas').length,
             legend: [...m.querySelectorAll('.legend span')].map((s) => s.textContent) };
  }),
  sensors: [...document.querySelectorAll('.sensor-reading')].map((d) => d.textContent),
}))js";

}  // namespace helmcal::test

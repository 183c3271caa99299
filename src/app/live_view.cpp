#include "app/live_view.hpp"

#include <fmt/format.h>

#include <chrono>
#include <iostream>

#include "live/live_address.hpp"
#include "live/preview.hpp"
#include "live/token.hpp"

namespace helmcal::app {

LiveView::LiveView(const std::string& address_text, bool yes, sequencer::Interrupts& interrupts) {
  const live::LiveAddress address =
      live::parse_live_address(address_text.empty() ? live::kDefaultLiveAddress : address_text);
  op = std::make_unique<live::LiveOperator>(std::cin, std::cerr, yes, interrupts);
  live::ServerOptions so;
  so.host = address.host;
  so.port = address.port;
  so.token = live::make_token();
  so.control = [o = op.get()](const std::string& action) { return o->control(action); };
  so.derive = live::preview_after_sweep;
  server = std::make_unique<live::LiveServer>(so);
  observer = std::make_unique<live::LiveObserver>(*server);
  if (!address.loopback) {
    std::cerr << fmt::format("helmcal: warning: the live view listens on {}:{}, not on loopback: anyone who can "
                             "reach this machine can watch the run (control still needs the token)\n",
                             address.host, server->port());
  }
}

void LiveView::publish_done(const std::string& outcome, const std::string& reason, bool report_written) {
  server->publish(live::done_event(outcome, reason, report_written));
  server->flush(std::chrono::milliseconds(1000));
}

}  // namespace helmcal::app

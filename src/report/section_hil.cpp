// A hil run: the session's figures from hil.json (budget, latency, rate, tracking, the clients
// dropped for silence) and the counts of hil.csv.
#include <fmt/format.h>

#include <sstream>

#include "report/html_sections.hpp"
#include "report/html_text.hpp"

namespace helmcal::report::html {

std::string hil_section(const HilView& v) {
  std::ostringstream h;
  h << "<table class=\"kv\">"
    << kv_row("sets in hil.csv", esc(fmt::format("{} ({} applied, {} refused)", v.rows, v.applied, v.refused)));
  if (v.summary) {
    const auto& s = *v.summary;
    h << kv_row("update budget of the lab", format_fixed(s.budget_hz, 1) + " per s")
      << kv_row("clients", std::to_string(s.clients))
      << kv_row("loop rate kept by the clients", format_fixed(s.rate_hz, 1) + " sets per s")
      << kv_row("latency, set received → the supply's last write done",
                "p50 " + format_fixed(s.latency_p50_ms, 2) + " ms, p99 " + format_fixed(s.latency_p99_ms, 2) +
                    " ms, max " + format_fixed(s.latency_max_ms, 2) + " ms (the loop's sets); p99 " +
                    format_fixed(s.reply_p99_ms, 2) + " ms to the reply, the statuses read")
      << kv_row("sets that waited for the coils to settle",
                fmt::format("{} (a connection's first, polarity reversals), at most ", s.settled_sets) +
                    format_fixed(s.settled_max_ms, 2) + " ms")
      << kv_row("client timeout", std::to_string(s.client_timeout_ms) + " ms")
      << kv_row("ended", esc(s.ended));
    for (const auto& t : s.timeouts) {
      h << kv_row(fmt::format("client {} silent", t.client),
                  "coils at zero " + format_fixed(t.zero_after_s, 3) + " s after its last message");
    }
  }
  h << kv_row("tracking error, reference − field asked, rms per axis",
              vector_text(v.traces.tracking_rms_ut, 4) + " µT, |" + format_fixed(v.traces.tracking_rms_norm_ut, 4) +
                  "| µT over " + std::to_string(v.traces.t_s.size()) + " sets")
    << "</table>";
  return h.str();
}

}  // namespace helmcal::report::html

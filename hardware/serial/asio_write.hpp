#pragma once
// A whole write on a Boost.Asio stream (serial_port or tcp::socket) that a signal does not fail.
// helmcal's Ctrl-C and SIGTERM handlers leave out SA_RESTART on purpose (common/signals.cpp: so a
// blocking terminal read returns at once), and Asio's synchronous write on a blocking descriptor
// does not retry a write(2) that a signal interrupted (boost/asio/detail/impl/descriptor_ops.ipp,
// sync_write: only would_block and try_again are waited out). So a Ctrl-C that pauses a campaign,
// arriving while a command went to the sensor or a polled reference, failed that write as if the
// device had gone (found by fuzz/bridge_line_target.cpp: libFuzzer's timer signal did the same).
#include <utility>  // before Asio: Boost 1.74 uses std::exchange without including it
#include <boost/asio.hpp>
#include <string_view>

namespace helmcal::hardware {

// Writes all of `data`, continuing after an interrupted write with the bytes not yet written;
// any other error is returned.
template <class Stream>
boost::system::error_code asio_write_all(Stream& stream, std::string_view data) {
  std::size_t written = 0;
  for (;;) {
    boost::system::error_code ec;
    written += boost::asio::write(stream, boost::asio::buffer(data.data() + written, data.size() - written), ec);
    if (ec != boost::asio::error::interrupted) return ec;
    if (written == data.size()) return {};
  }
}

}  // namespace helmcal::hardware

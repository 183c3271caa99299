#pragma once
// A read with a timeout on a Boost.Asio stream (serial_port or tcp::socket): start an async read,
// run the context for the timeout, cancel if it has not completed. Single-threaded use only.
#include <sys/ioctl.h>

#include <utility>  // before Asio: Boost 1.74 uses std::exchange without including it
#include <boost/asio.hpp>
#include <chrono>
#include <cstddef>

namespace helmcal::hardware {

struct AsioReadResult {
  std::size_t bytes = 0;
  boost::system::error_code error;  // empty on success and on timeout
};

template <class Stream>
AsioReadResult asio_read_for(boost::asio::io_context& io, Stream& stream, char* buffer,
                             std::size_t size, std::chrono::milliseconds timeout) {
  AsioReadResult result;
  bool done = false;
  stream.async_read_some(boost::asio::buffer(buffer, size),
                         [&](const boost::system::error_code& ec, std::size_t n) {
                           result.error = ec;
                           result.bytes = n;
                           done = true;
                         });
  io.restart();
  io.run_for(timeout);
  if (!done) {
    boost::system::error_code ignored;
    stream.cancel(ignored);
    io.restart();
    io.run();  // lets the handler run with operation_aborted (or with data, if it raced)
  }
  if (result.error == boost::asio::error::operation_aborted) result.error = {};
  return result;
}

// Bytes that can be read now without blocking (FIONREAD works on ttys and sockets alike).
inline std::size_t asio_bytes_ready(int native_handle) {
  int n = 0;
  if (::ioctl(native_handle, FIONREAD, &n) != 0 || n < 0) return 0;
  return static_cast<std::size_t>(n);
}

}  // namespace helmcal::hardware

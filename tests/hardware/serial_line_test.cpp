// SerialLine backends over real pseudo-terminals and a loopback TCP socket.
#include <arpa/inet.h>
#include <pthread.h>
#include <signal.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <pty.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "common/clock.hpp"
#include "common/error.hpp"
#include "hardware/hardware_error.hpp"
#include "hardware/serial/line_assembler.hpp"
#include "hardware/serial/line_checksum.hpp"
#include "tests/support/pty.hpp"
#include "hardware/serial/serial_backends.hpp"
#include "hardware/serial_line.hpp"
#include "tests/support/temp_dir.hpp"

namespace {

using namespace std::chrono_literals;
using helmcal::hardware::HardwareError;
using helmcal::hardware::LineAssembler;
using helmcal::hardware::SerialSettings;

using helmcal::test_support::Pty;

std::vector<std::string> drain(LineAssembler& a) {
  std::vector<std::string> out;
  while (auto l = a.next_line()) out.push_back(*l);
  return out;
}

TEST(LineAssembler, EveryTerminatorAndEverySplit) {
  const std::string stream = "one\ntwo\r\nthree\rfour\r\n\r\nfive\n";
  const std::vector<std::string> expected{"one", "two", "three", "four", "five"};
  // Feed the stream split at every position, in two pieces: the lines must not depend on it.
  for (std::size_t cut = 0; cut <= stream.size(); ++cut) {
    LineAssembler a;
    a.feed(std::string_view(stream).substr(0, cut));
    a.feed(std::string_view(stream).substr(cut));
    EXPECT_EQ(drain(a), expected) << "split at " << cut;
  }
  // And one byte at a time.
  LineAssembler a;
  for (const char c : stream) a.feed(std::string_view(&c, 1));
  EXPECT_EQ(drain(a), expected);
}

TEST(LineAssembler, CrThenLfAcrossFeedsIsOneTerminator) {
  LineAssembler a;
  a.feed("abc\r");
  EXPECT_EQ(a.next_line().value_or(""), "abc");  // a "\r" line is complete at once
  a.feed("\ndef\n");
  EXPECT_EQ(drain(a), (std::vector<std::string>{"def"}));
}

TEST(LineAssembler, OverlongNoiseIsCutIntoLines) {
  LineAssembler a;
  a.feed(std::string(LineAssembler::kMaxLineBytes + 10, 'x'));
  const auto first = a.next_line();
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->size(), LineAssembler::kMaxLineBytes);
}

TEST(LineAssembler, DropReceivedAlsoSkipsTheRestOfTheLineInProgress) {
  LineAssembler a;
  a.feed("old1\nold2\nsta");
  a.drop_received();
  a.feed("le\nfresh\n");
  EXPECT_EQ(drain(a), (std::vector<std::string>{"fresh"}));
}

TEST(LineAssembler, DropReceivedAfterACutStreamSkipsToTheNextTerminator) {
  LineAssembler a;
  a.feed("old1\n");
  a.drop_received(/*stream_cut=*/true);  // the OS dropped bytes: what comes next may be a tail
  a.feed("345 -2345 43000\nfresh\n");
  EXPECT_EQ(drain(a), (std::vector<std::string>{"fresh"}));
}

TEST(LineAssembler, AfterACutAReplyOrATerminatorFirstIsALineBoundary) {
  // A device idle when the host flushed: its reply to the next command starts with '#' and must
  // not be taken for the tail of a cut sample (the driver would wait and ask again).
  LineAssembler a;
  a.drop_received(/*stream_cut=*/true);
  a.feed("#ID HMC5883L-BRIDGE 1.0\n");
  EXPECT_EQ(drain(a), (std::vector<std::string>{"#ID HMC5883L-BRIDGE 1.0"}));
  a.drop_received(/*stream_cut=*/true);
  a.feed("\n12 34 56\n");
  EXPECT_EQ(drain(a), (std::vector<std::string>{"12 34 56"}));
}

TEST(LineAssembler, AfterACutAReplyStillEndsAHeldLineInProgress) {
  // A line was in progress before the drop: whatever comes next is its tail, '#' or not.
  LineAssembler a;
  a.feed("12 3");
  a.drop_received(/*stream_cut=*/true);
  a.feed("4 56 #x\nfresh\n");
  EXPECT_EQ(drain(a), (std::vector<std::string>{"fresh"}));
}

TEST(LineAssembler, DropReceivedAtALineBoundaryKeepsTheNextLine) {
  LineAssembler a;
  a.feed("old1\r\n");
  a.drop_received();
  a.feed("fresh\r\n");
  EXPECT_EQ(drain(a), (std::vector<std::string>{"fresh"}));
}

TEST(LineChecksum, RoundTripAndCorruption) {
  const std::string line = helmcal::hardware::with_checksum("S,12,-34,567");
  ASSERT_EQ(line.size(), std::string("S,12,-34,567").size() + 3);
  EXPECT_EQ(helmcal::hardware::verify_checksum(line).value_or("?"), "S,12,-34,567");
  std::string corrupted = line;
  corrupted[3] = '3';
  EXPECT_FALSE(helmcal::hardware::verify_checksum(corrupted).has_value());
  EXPECT_FALSE(helmcal::hardware::verify_checksum("S,12,-34,567").has_value());
  EXPECT_FALSE(helmcal::hardware::verify_checksum(line.substr(0, 6)).has_value());
}

TEST(SerialBackend, ChosenFromThePath) {
  using helmcal::hardware::choose_backend;
  Pty pty;
  EXPECT_EQ(choose_backend({.path = pty.path}), "asio");
  EXPECT_EQ(choose_backend({.path = "tcp://127.0.0.1:4001"}), "tcp");
  // A symlink to a pseudo-terminal (the simulator's stable link) resolves to it.
  const helmcal::test_support::TempDir links("test-link");
  const auto link = links.path() / "ttyLINK";
  std::filesystem::create_symlink(pty.path, link);
  EXPECT_EQ(choose_backend({.path = link.string()}), "asio");
  // Real ports go to libserialport when the kernel lists them; an explicit backend wins.
  if (std::filesystem::exists("/sys/class/tty/ttyS0/device")) {
    EXPECT_EQ(choose_backend({.path = "/dev/ttyS0"}), "serialport");
  }
  EXPECT_EQ(choose_backend({.path = pty.path, .backend = "serialport"}), "serialport");
  EXPECT_THROW(choose_backend({.path = pty.path, .backend = "usb"}), helmcal::InputError);
  EXPECT_THROW(helmcal::hardware::make_serial_line({.path = "tcp://nohostport"}), helmcal::InputError);
  EXPECT_THROW(helmcal::hardware::make_serial_line({.path = ""}), helmcal::InputError);
}

TEST(AsioSerialLine, ReadsLinesWrittenInPiecesWithEveryTerminator) {
  Pty pty;
  auto line = helmcal::hardware::make_serial_line({.path = pty.path});
  line->open();
  ASSERT_TRUE(line->is_open());
  std::thread writer([&] {
    pty.send("alp");
    std::this_thread::sleep_for(20ms);
    pty.send("ha\r");
    std::this_thread::sleep_for(20ms);
    pty.send("\nbeta\rgamma\n");
  });
  EXPECT_EQ(line->read_line(1000ms).value_or("<timeout>"), "alpha");
  EXPECT_EQ(line->read_line(1000ms).value_or("<timeout>"), "beta");
  EXPECT_EQ(line->read_line(1000ms).value_or("<timeout>"), "gamma");
  writer.join();
  line->write("ID?\n");
  EXPECT_EQ(pty.receive(500ms), "ID?\n");
}

extern "C" void on_test_signal(int) {}

// helmcal's Ctrl-C handler does not restart system calls (common/signals.cpp), so an operator's
// pause can interrupt a write that waits for the line: the write must go on, not fail as if the
// device had gone. The pty holds far less than is written here, so the write waits for the master
// end to read while signals interrupt it.
TEST(AsioSerialLine, AWriteInterruptedByASignalCompletes) {
  Pty pty;
  auto line = helmcal::hardware::make_serial_line({.path = pty.path});
  line->open();
  struct sigaction handler {}, previous {};
  handler.sa_handler = on_test_signal;
  sigemptyset(&handler.sa_mask);
  handler.sa_flags = 0;  // no SA_RESTART, as helmcal's own handlers
  ASSERT_EQ(::sigaction(SIGUSR1, &handler, &previous), 0);

  const std::string data(1 << 20, 'x');
  std::string error;
  std::atomic<bool> written{false};
  std::thread writer([&] {
    try {
      line->write(data);
    } catch (const std::exception& e) {
      error = e.what();
    }
    written = true;
  });
  std::size_t received = 0;
  int signals = 0;
  ::fcntl(pty.master, F_SETFL, ::fcntl(pty.master, F_GETFL) | O_NONBLOCK);
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (received < data.size() && std::chrono::steady_clock::now() < deadline) {
    // Two signals with nothing read between them: the first ends a write that had written some
    // bytes (it returns their count), the second lands on the write that follows, which has
    // written nothing into the full pty, and that one fails with EINTR.
    for (int k = 0; k < 2 && !written && signals < 40; ++k) {
      std::this_thread::sleep_for(10ms);
      ::pthread_kill(writer.native_handle(), SIGUSR1);
      ++signals;
    }
    char buffer[4096];
    const ssize_t n = ::read(pty.master, buffer, sizeof buffer);
    if (n > 0) {
      received += static_cast<std::size_t>(n);
    } else if (written) {
      break;
    } else {
      std::this_thread::sleep_for(1ms);
    }
  }
  writer.join();
  ::sigaction(SIGUSR1, &previous, nullptr);
  EXPECT_EQ(error, "");
  EXPECT_EQ(received, data.size());
  EXPECT_GT(signals, 0);
}

TEST(AsioSerialLine, TimesOutWithinBoundsAndDiscardsInput) {
  Pty pty;
  auto line = helmcal::hardware::make_serial_line({.path = pty.path, .baud = 9600});
  line->open();
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(line->read_line(50ms).has_value());
  const auto waited = std::chrono::steady_clock::now() - t0;
  EXPECT_GE(waited, 45ms);
  EXPECT_LT(waited, 1000ms);  // bounded, not a hang (loose: shared machine)
  pty.send("stale1\nstale2\nsta");
  std::this_thread::sleep_for(30ms);
  line->discard_input();
  pty.send("le\nfresh\n");  // the rest of the line begun before the discard is stale too
  EXPECT_EQ(line->read_line(500ms).value_or("<timeout>"), "fresh");
}

// A line's stamp is the last moment the line was found idle before its first byte came: what
// waited in the buffer (and the rest of a line begun then) carries a time before a mark taken
// later, a line sent after the reader found the line idle again carries one at or after it.
TEST(AsioSerialLine, StampsEachLineWithTheLastIdleMomentBeforeItsFirstByte) {
  helmcal::ManualClock clock;
  Pty pty;
  auto line = helmcal::hardware::make_serial_line({.path = pty.path}, clock);
  line->open();
  const auto opened = clock.now();
  pty.send("old1\nold2\nol");
  std::this_thread::sleep_for(30ms);
  clock.advance(1s);
  const auto mark = clock.now();
  const auto first = line->read_received_line(500ms);
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->text, "old1");
  EXPECT_EQ(first->began_after, opened) << "it waited in the buffer: all that is known is that it came after the open";
  const auto second = line->read_received_line(500ms);
  ASSERT_TRUE(second.has_value());
  EXPECT_EQ(second->text, "old2");
  EXPECT_LT(second->began_after, mark);
  std::thread writer([&] {
    std::this_thread::sleep_for(50ms);
    pty.send("d3\nnew\n");
  });
  const auto third = line->read_received_line(1000ms);
  const auto fourth = line->read_received_line(1000ms);
  writer.join();
  ASSERT_TRUE(third.has_value());
  ASSERT_TRUE(fourth.has_value());
  EXPECT_EQ(third->text, "old3");
  EXPECT_LT(third->began_after, mark) << "its first bytes waited in the buffer";
  EXPECT_EQ(fourth->text, "new");
  EXPECT_GE(fourth->began_after, mark) << "sent after the reader had found the line idle after the mark";
}

TEST(AsioSerialLine, ClosedPeerIsAHardwareErrorNotAHang) {
  Pty pty;
  auto line = helmcal::hardware::make_serial_line({.path = pty.path});
  line->open();
  pty.close_slave();
  pty.close_master();  // the device is unplugged
  EXPECT_THROW(
      {
        for (int i = 0; i < 20; ++i) line->read_line(50ms);
      },
      HardwareError);
  EXPECT_FALSE(line->is_open());
}

TEST(AsioSerialLine, MissingDeviceNamesThePath) {
  auto line = helmcal::hardware::make_serial_line({.path = "/dev/pts/does-not-exist", .backend = "asio"});
  try {
    line->open();
    FAIL() << "opened a missing device";
  } catch (const HardwareError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/pts/does-not-exist"), std::string::npos);
  }
}

TEST(SerialportLine, CannotOpenAPseudoTerminalAndSaysSo) {
  // The fact docs/serial.md records: libserialport 0.1.1 cannot open /dev/pts/N. If a newer version
  // can, this test shows it and the auto choice may be revisited.
  Pty pty;
  auto line = helmcal::hardware::make_serial_line({.path = pty.path, .backend = "serialport"});
  try {
    line->open();
    line->close();
    GTEST_SKIP() << "this libserialport opens pseudo-terminals";
  } catch (const HardwareError& e) {
    EXPECT_NE(std::string(e.what()).find(pty.path), std::string::npos);
  }
}

// A one-connection TCP server on loopback, standing in for ser2net.
struct LoopbackServer {
  int listen_fd = -1;
  int port = 0;
  int client = -1;
  LoopbackServer() {
    listen_fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    addr.sin_port = 0;
    if (::bind(listen_fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) throw std::runtime_error("bind");
    ::listen(listen_fd, 1);
    socklen_t len = sizeof addr;
    ::getsockname(listen_fd, reinterpret_cast<sockaddr*>(&addr), &len);
    port = ntohs(addr.sin_port);
  }
  ~LoopbackServer() {
    if (client >= 0) ::close(client);
    ::close(listen_fd);
  }
  void accept_one() { client = ::accept(listen_fd, nullptr, nullptr); }
  void send(const std::string& s) const { ASSERT_EQ(::send(client, s.data(), s.size(), 0), static_cast<ssize_t>(s.size())); }
};

TEST(TcpSerialLine, ReadsSplitLinesAndWritesOverLoopback) {
  LoopbackServer server;
  auto line = helmcal::hardware::make_serial_line({.path = "tcp://127.0.0.1:" + std::to_string(server.port)});
  std::thread acceptor([&] { server.accept_one(); });
  line->open();
  acceptor.join();
  ASSERT_GE(server.client, 0);
  server.send("R,1.0,");
  std::thread later([&] {
    std::this_thread::sleep_for(20ms);
    server.send("2.0,3.0\r\nnext\r");
  });
  EXPECT_EQ(line->read_line(1000ms).value_or("<timeout>"), "R,1.0,2.0,3.0");
  EXPECT_EQ(line->read_line(1000ms).value_or("<timeout>"), "next");
  later.join();
  EXPECT_FALSE(line->read_line(30ms).has_value());
  line->write("Q\n");
  char buffer[8] = {};
  EXPECT_EQ(::recv(server.client, buffer, sizeof buffer, 0), 2);
  EXPECT_EQ(std::string(buffer, 2), "Q\n");
  // The server drops the connection: a clear error, not a hang.
  ::close(server.client);
  server.client = -1;
  EXPECT_THROW(line->read_line(500ms), HardwareError);
  EXPECT_FALSE(line->is_open());
}

TEST(TcpSerialLine, RefusedConnectionIsAHardwareError) {
  int port = 0;
  {
    LoopbackServer gone;  // a port that was free a moment ago
    port = gone.port;
  }
  auto line = helmcal::hardware::make_serial_line({.path = "tcp://127.0.0.1:" + std::to_string(port)});
  EXPECT_THROW(line->open(), HardwareError);
}

}  // namespace

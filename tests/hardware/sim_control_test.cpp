// The simulation control channel: protocol interpreter, TCP server and client, end to end over
// loopback, against a fake target (the whole simulated lab is in simulated_lab_test.cpp).
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <thread>

#include "common/error.hpp"
#include "hardware/hardware_error.hpp"
#include "hardware/sim/control_protocol.hpp"
#include "hardware/sim/control_server.hpp"
#include "hardware/sim/sim_control_client.hpp"
#include "hardware/tcp_endpoint.hpp"

namespace {

using namespace helmcal;
using hardware::Orientation;
using hardware::Vec3;
using sim::SerialDevice;
using sim::SerialFaultState;

class FakeTarget : public sim::ControlTarget {
 public:
  void set_orientation(Orientation o) override { orientation_ = o; }
  Orientation orientation() const override { return orientation_; }
  sim::SimSupplyState supply_state() const override { return supply; }
  sim::SimRelayState relay_state() const override { return relays; }
  Vec3 field_at_centre_ut() const override { return Vec3(1.5, -2.25, 3); }
  Vec3 field_in_sensor_frame_ut() const override { return hardware::rotation(orientation_) * Vec3(1.5, -2.25, 3); }
  void set_modbus_faults(const sim::SimModbusFaults& f) override { modbus = f; }
  sim::SimModbusFaults modbus_faults() const override { return modbus; }
  void close_modbus_connections() override { ++closes; }
  void trip_supply(int bit) override { supply.status_bits |= static_cast<std::uint16_t>(1u << bit); }
  void set_serial_faults(SerialDevice d, const SerialFaultState& f) override {
    (d == SerialDevice::sensor ? sensor : reference) = f;
  }
  SerialFaultState serial_faults(SerialDevice d) const override { return d == SerialDevice::sensor ? sensor : reference; }

  Orientation orientation_ = Orientation::initial;
  sim::SimSupplyState supply;
  sim::SimRelayState relays;
  sim::SimModbusFaults modbus;
  SerialFaultState sensor, reference;
  int closes = 0;
};

// A target with several sensors by name; the first is also SerialDevice::sensor.
class TwoSensorTarget : public FakeTarget {
 public:
  std::vector<std::string> sensor_names() const override { return {"adcs", "boom"}; }
  void set_named_sensor_faults(const std::string& name, const SerialFaultState& f) override {
    (name == "adcs" ? sensor : boom) = f;
  }
  SerialFaultState named_sensor_faults(const std::string& name) const override { return name == "adcs" ? sensor : boom; }
  SerialFaultState boom;
};

TEST(ControlProtocol, ANamedSensorHasItsOwnFaults) {
  TwoSensorTarget t;
  EXPECT_EQ(sim::handle_control_line(t, "fault sensor:boom unplug garbage=0.5"),
            "ok sensor:boom garbage=0.5 partial=0 stall=off unplugged=yes overflow=off");
  EXPECT_TRUE(t.boom.unplugged);
  EXPECT_FALSE(t.sensor.unplugged);
  const std::string all = sim::handle_control_line(t, "faults?");
  EXPECT_NE(all.find(" | sensor:adcs garbage=0 partial=0 stall=off unplugged=no"), std::string::npos) << all;
  EXPECT_NE(all.find(" | sensor:boom garbage=0.5 partial=0 stall=off unplugged=yes"), std::string::npos) << all;
  EXPECT_EQ(sim::handle_control_line(t, "fault sensor:mast unplug"), "error no sensor named 'mast'; sensors: adcs, boom");
  EXPECT_EQ(sim::handle_control_line(t, "fault clear"), "ok faults cleared");
  EXPECT_FALSE(t.boom.unplugged);
  EXPECT_EQ(t.boom.garbage_probability, 0.0);
}

TEST(ControlProtocol, AOneSensorTargetKnowsNoNamedSensorsAndKeepsItsReplies) {
  FakeTarget t;
  EXPECT_EQ(sim::handle_control_line(t, "fault sensor:sensor unplug").rfind("error no sensor named 'sensor'", 0), 0u);
  EXPECT_EQ(sim::handle_control_line(t, "faults?").find("sensor:"), std::string::npos);
}

TEST(ControlProtocol, OrientAndQuery) {
  FakeTarget t;
  EXPECT_EQ(sim::handle_control_line(t, "orient z180"), "ok orientation z180");
  EXPECT_EQ(t.orientation_, Orientation::z180);
  EXPECT_EQ(sim::handle_control_line(t, "orientation?"), "ok z180");
  EXPECT_EQ(sim::handle_control_line(t, "  orient   x180 \r"), "ok orientation x180");
  EXPECT_EQ(t.orientation_, Orientation::x180);
}

TEST(ControlProtocol, BadRequestsAreRefusedWithAReason) {
  FakeTarget t;
  EXPECT_EQ(sim::handle_control_line(t, "orient z90").rfind("error unknown orientation 'z90'", 0), 0u);
  EXPECT_EQ(t.orientation_, Orientation::initial);
  EXPECT_EQ(sim::handle_control_line(t, "launch").rfind("error unknown request", 0), 0u);
  EXPECT_EQ(sim::handle_control_line(t, "").rfind("error", 0), 0u);
  EXPECT_EQ(sim::handle_control_line(t, "fault modbus drop=1.5").rfind("error drop must be a probability", 0), 0u);
  EXPECT_EQ(sim::handle_control_line(t, "fault modbus drop=abc").rfind("error", 0), 0u);
  EXPECT_EQ(sim::handle_control_line(t, "fault sensor stall=maybe").rfind("error stall must be on or off", 0), 0u);
  EXPECT_EQ(sim::handle_control_line(t, "fault supply trip=99").rfind("error trip must be an integer", 0), 0u);
  EXPECT_EQ(t.modbus.drop_probability, 0.0);
  EXPECT_EQ(t.supply.status_bits, 0);
}

TEST(ControlProtocol, FaultsChangeOnlyWhatIsNamed) {
  FakeTarget t;
  EXPECT_EQ(sim::handle_control_line(t, "fault modbus drop=0.25 late_ms=40"),
            "ok modbus drop=0.25 late=0 late_ms=40 exception=0");
  EXPECT_EQ(sim::handle_control_line(t, "fault modbus exception=0.5").rfind("ok", 0), 0u);
  EXPECT_DOUBLE_EQ(t.modbus.drop_probability, 0.25);
  EXPECT_DOUBLE_EQ(t.modbus.exception_probability, 0.5);
  EXPECT_EQ(t.modbus.late_ms, 40);

  EXPECT_EQ(sim::handle_control_line(t, "fault modbus close").rfind("ok", 0), 0u);
  EXPECT_EQ(t.closes, 1);

  EXPECT_EQ(sim::handle_control_line(t, "fault sensor garbage=0.1 stall=on"),
            "ok sensor garbage=0.1 partial=0 stall=on unplugged=no overflow=off");
  EXPECT_EQ(sim::handle_control_line(t, "fault reference unplug overflow=on").rfind("ok reference", 0), 0u);
  EXPECT_TRUE(t.reference.unplugged);
  EXPECT_TRUE(t.reference.overflow);
  EXPECT_FALSE(t.sensor.unplugged);
  EXPECT_EQ(sim::handle_control_line(t, "fault reference replug").rfind("ok", 0), 0u);
  EXPECT_FALSE(t.reference.unplugged);
  EXPECT_TRUE(t.reference.overflow);

  EXPECT_EQ(sim::handle_control_line(t, "fault supply trip=1"), "ok supply tripped bit 1");
  EXPECT_EQ(t.supply.status_bits, 2);

  EXPECT_EQ(sim::handle_control_line(t, "fault clear"), "ok faults cleared");
  EXPECT_EQ(t.modbus.drop_probability, 0.0);
  EXPECT_FALSE(t.sensor.stalled);
  EXPECT_FALSE(t.reference.overflow);
}

class ControlOverTcp : public ::testing::Test {
 protected:
  void SetUp() override {
    server = std::make_unique<sim::ControlServer>(
        [this](std::string_view line) { return sim::handle_control_line(target, line); });
    server->start();
  }
  FakeTarget target;
  std::unique_ptr<sim::ControlServer> server;
};

TEST_F(ControlOverTcp, ListensOnLoopbackWithAnEphemeralPort) {
  EXPECT_GT(server->port(), 0);
  EXPECT_EQ(server->endpoint(), "tcp://127.0.0.1:" + std::to_string(server->port()));
}

TEST_F(ControlOverTcp, ClientTurnsTheFixtureAndReadsState) {
  sim::SimControlClient client(server->endpoint());
  client.set_orientation(Orientation::y180);
  EXPECT_EQ(target.orientation_, Orientation::y180);
  EXPECT_EQ(client.orientation(), Orientation::y180);

  target.supply.outputs_on = true;
  target.supply.setpoint_a = Vec3(0.5, -0.25, 1.125);
  target.supply.output_a = Vec3(0.4, -0.2, 1.0);
  target.supply.status_bits = 5;
  const auto s = client.supply_state();
  EXPECT_TRUE(s.outputs_on);
  EXPECT_TRUE(s.setpoint_a.isApprox(target.supply.setpoint_a));
  EXPECT_TRUE(s.output_a.isApprox(target.supply.output_a));
  EXPECT_EQ(s.status_bits, 5);

  EXPECT_FALSE(client.relay_state().present) << "a bipolar supply has no relays";
  target.relays = {true, {false, true, true}, 4, 1};
  const auto r = client.relay_state();
  EXPECT_TRUE(r.present);
  EXPECT_EQ(r.reversed, (std::array<bool, 3>{false, true, true}));
  EXPECT_EQ(r.switches, 4);
  EXPECT_EQ(r.under_current, 1);
  EXPECT_EQ(sim::handle_control_line(target, "relays?"), "ok relays=on reversed=011 switches=4 under_current=1");

  const auto [centre, sensor] = client.field_ut();
  EXPECT_TRUE(centre.isApprox(Vec3(1.5, -2.25, 3)));
  EXPECT_TRUE(sensor.isApprox(Vec3(-1.5, -2.25, -3)));  // y180 = diag(-1, 1, -1)
}

TEST_F(ControlOverTcp, ClientInjectsFaults) {
  sim::SimControlClient client(server->endpoint());
  client.set_modbus_faults({0.125, 0.5, 30, 0.0625});
  EXPECT_DOUBLE_EQ(target.modbus.drop_probability, 0.125);
  EXPECT_DOUBLE_EQ(target.modbus.late_probability, 0.5);
  EXPECT_EQ(target.modbus.late_ms, 30);
  EXPECT_DOUBLE_EQ(target.modbus.exception_probability, 0.0625);
  client.close_modbus_connections();
  EXPECT_EQ(target.closes, 1);
  client.trip_supply(0);
  EXPECT_EQ(target.supply.status_bits, 1);
  sim::SimSerialFaults f;
  f.partial_probability = 0.75;
  f.unplugged = true;
  client.set_serial_faults("sensor", f);
  EXPECT_DOUBLE_EQ(target.sensor.partial_probability, 0.75);
  EXPECT_TRUE(target.sensor.unplugged);
  client.clear_faults();
  EXPECT_FALSE(target.sensor.unplugged);
  EXPECT_EQ(target.modbus.late_ms, 0);
}

TEST_F(ControlOverTcp, RefusalBecomesAHardwareErrorWithTheReason) {
  sim::SimControlClient client(server->endpoint());
  try {
    client.command("orient sideways");
    FAIL() << "no error";
  } catch (const hardware::HardwareError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown orientation 'sideways'"), std::string::npos) << e.what();
  }
  // The connection survives a refusal.
  EXPECT_EQ(client.orientation(), Orientation::initial);
}

TEST_F(ControlOverTcp, TwoClientsAtOnce) {
  sim::SimControlClient a(server->endpoint());
  sim::SimControlClient b(server->endpoint());
  a.set_orientation(Orientation::z180);
  EXPECT_EQ(b.orientation(), Orientation::z180);
  b.set_orientation(Orientation::x180);
  EXPECT_EQ(a.orientation(), Orientation::x180);
}

TEST_F(ControlOverTcp, OverlongLineDropsTheConnectionButNotTheServer) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(server->port()));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  const std::string junk(10000, 'x');
  (void)::send(fd, junk.data(), junk.size(), MSG_NOSIGNAL);
  char buf[16];
  timeval tv{2, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  EXPECT_LE(::recv(fd, buf, sizeof buf, 0), 0);  // closed (0) or reset (-1), never a reply
  ::close(fd);
  sim::SimControlClient client(server->endpoint());
  EXPECT_NO_THROW(client.command("ping"));
}

TEST_F(ControlOverTcp, ClientFailsClearlyWhenTheSimulatorIsGone) {
  const std::string endpoint = server->endpoint();
  sim::SimControlClient client(endpoint, std::chrono::milliseconds(500));
  EXPECT_NO_THROW(client.command("ping"));
  server->stop();
  try {
    client.command("ping");
    FAIL() << "no error";
  } catch (const hardware::HardwareError& e) {
    EXPECT_NE(std::string(e.what()).find(endpoint), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("helmcal simulate"), std::string::npos) << e.what();
  }
}

TEST(ControlEndpoint, ParsesOnlyTcpHostPort) {
  EXPECT_EQ(hardware::parse_tcp_endpoint("tcp://127.0.0.1:5020"), std::make_pair(std::string("127.0.0.1"), 5020));
  EXPECT_THROW(hardware::parse_tcp_endpoint("127.0.0.1:5020"), InputError);
  EXPECT_THROW(hardware::parse_tcp_endpoint("tcp://127.0.0.1:"), InputError);
  EXPECT_THROW(hardware::parse_tcp_endpoint("tcp://127.0.0.1:99999"), InputError);
  EXPECT_THROW(hardware::parse_tcp_endpoint("tcp://127.0.0.1:12ab"), InputError);
}

TEST(ControlServerBind, RefusesAnAddressInUse) {
  sim::ControlServer first([](std::string_view) { return std::string("ok"); });
  first.start();
  sim::ControlServer second([](std::string_view) { return std::string("ok"); }, "127.0.0.1", first.port());
  EXPECT_THROW(second.start(), JobError);
}

}  // namespace

// The lab lock (hardware/lab_lock.hpp): one holder per endpoint, the holder named, several
// endpoints taken in one fixed order, and a lock of a process that has ended free at once.
#include <gtest/gtest.h>
#include <pty.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <optional>
#include <vector>

#include "hardware/lab_lock.hpp"
#include "support/temp_dir.hpp"

namespace {

using namespace helmcal::hardware;
using helmcal::test_support::TempDir;

LockEndpoint tcp(int port, int unit) {
  LockEndpoint e;
  e.kind = LockEndpoint::Kind::tcp;
  e.host = "127.0.0.1";
  e.port = port;
  e.unit = unit;
  return e;
}

LockHolder holder(const std::string& command, const std::string& folder) {
  return LockHolder{static_cast<long>(::getpid()), command, folder};
}

TEST(LabLock, ASecondHolderIsRefusedNamingTheFirst) {
  TempDir dir("lock");
  LabLock first({tcp(1502, 1)}, holder("run", "runs/a"), dir.path().string());
  try {
    LabLock second({tcp(1502, 1)}, holder("field", ""), dir.path().string());
    FAIL() << "the second lock was granted";
  } catch (const LabBusy& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("tcp:127.0.0.1:1502:1"), std::string::npos) << what;
    EXPECT_NE(what.find("pid " + std::to_string(::getpid())), std::string::npos) << what;
    EXPECT_NE(what.find("helmcal run"), std::string::npos) << what;
    EXPECT_NE(what.find("runs/a"), std::string::npos) << what;
  }
}

TEST(LabLock, OtherUnitsAndPortsAreOtherLabs) {
  TempDir dir("lock");
  LabLock a({tcp(1502, 1)}, holder("run", ""), dir.path().string());
  // Held all at once, one lock file each; while each is held its own lab is refused, so the
  // others' going through is their being other labs, not the lock doing nothing.
  std::optional<LabLock> other_unit, other_port;
  EXPECT_NO_THROW(other_unit.emplace(std::vector<LockEndpoint>{tcp(1502, 2)}, holder("run", ""), dir.path().string()));
  EXPECT_NO_THROW(other_port.emplace(std::vector<LockEndpoint>{tcp(1503, 1)}, holder("run", ""), dir.path().string()));
  EXPECT_EQ(dir.entries().size(), 3u);
  for (const LockEndpoint& held : {tcp(1502, 1), tcp(1502, 2), tcp(1503, 1)}) {
    EXPECT_THROW(LabLock({held}, holder("field", ""), dir.path().string()), LabBusy) << held.port << ":" << held.unit;
  }
}

// Two names of one host are one supply: the host is resolved before it becomes a key.
TEST(LabLock, LocalhostAnd127001AreOneLab) {
  TempDir dir("lock");
  LockEndpoint by_name = tcp(1502, 1);
  by_name.host = "localhost";
  LabLock first({by_name}, holder("run", "runs/a"), dir.path().string());
  EXPECT_EQ(first.keys(), std::vector<std::string>{"tcp:127.0.0.1:1502:1"});
  EXPECT_THROW(LabLock({tcp(1502, 1)}, holder("field", ""), dir.path().string()), LabBusy);
}

TEST(LabLock, ReleasedOnDestructionAndOnAPartialFailure) {
  TempDir dir("lock");
  {
    LabLock a({tcp(1, 1)}, holder("run", ""), dir.path().string());
  }
  LabLock b({tcp(2, 1)}, holder("run", ""), dir.path().string());
  // 1 is free, 2 is held: the attempt fails and must not keep 1.
  EXPECT_THROW(LabLock({tcp(1, 1), tcp(2, 1)}, holder("check", ""), dir.path().string()), LabBusy);
  EXPECT_NO_THROW(LabLock({tcp(1, 1)}, holder("check", ""), dir.path().string()));
  // A clean release removes its lock file: nothing piles up in the runtime folder.
  EXPECT_EQ(dir.entries().size(), 1u);
}

TEST(LabLock, SeveralEndpointsAreTakenInOneOrderWhateverTheListOrder) {
  TempDir dir("lock");
  LabLock a({tcp(3, 1), tcp(1, 1), tcp(2, 1)}, holder("run", ""), dir.path().string());
  ASSERT_EQ(a.keys().size(), 3u);
  EXPECT_EQ(a.keys()[0], "tcp:127.0.0.1:1:1");
  EXPECT_EQ(a.keys()[2], "tcp:127.0.0.1:3:1");
}

TEST(LabLock, TheLockOfAKilledProcessIsTakenOver) {
  TempDir dir("lock");
  int to_parent[2];
  ASSERT_EQ(::pipe(to_parent), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    try {
      LabLock held({tcp(7, 1)}, LockHolder{static_cast<long>(::getpid()), "run", "runs/x"}, dir.path().string());
      (void)!::write(to_parent[1], "L", 1);
      ::pause();
    } catch (...) {
    }
    ::_exit(1);
  }
  char c = 0;
  ASSERT_EQ(::read(to_parent[0], &c, 1), 1);
  EXPECT_THROW(LabLock({tcp(7, 1)}, holder("run", ""), dir.path().string()), LabBusy);
  ::kill(child, SIGKILL);
  ::waitpid(child, nullptr, 0);
  // Its lock file is still there (a killed process removes nothing), naming the dead holder.
  ASSERT_EQ(dir.entries().size(), 1u);
  LabLock mine({tcp(7, 1)}, holder("field", "runs/y"), dir.path().string());
  const LockHolder now = read_lock_holder((dir.path() / dir.entries()[0]).string());
  EXPECT_EQ(now.pid, static_cast<long>(::getpid()));
  EXPECT_EQ(now.command, "field");
  EXPECT_EQ(now.run_folder, "runs/y");
  ::close(to_parent[0]);
  ::close(to_parent[1]);
}

TEST(LabLock, ASerialDeviceNodeIsFlockedUnderItsRealName) {
  TempDir dir("lock");
  int master = -1, slave = -1;
  char name[256];
  ASSERT_EQ(::openpty(&master, &slave, name, nullptr, nullptr), 0);
  const auto link = dir.path() / "sensor";
  std::filesystem::create_symlink(name, link);
  LockEndpoint by_link;
  by_link.device = link.string();
  LockEndpoint by_name;
  by_name.device = name;
  EXPECT_EQ(by_link.key(), by_name.key());
  const auto runtime = dir.path() / "run";
  {
    LabLock a({by_link}, holder("run", ""), runtime.string());
    EXPECT_THROW(LabLock({by_name}, holder("read", ""), runtime.string()), LabBusy);
    // The node itself is locked too: a program that flocks the device sees it taken.
    const int other = ::open(name, O_RDWR | O_NOCTTY | O_NONBLOCK);
    ASSERT_GE(other, 0);
    EXPECT_NE(::flock(other, LOCK_EX | LOCK_NB), 0);
    ::close(other);
  }
  const int other = ::open(name, O_RDWR | O_NOCTTY | O_NONBLOCK);
  ASSERT_GE(other, 0);
  EXPECT_EQ(::flock(other, LOCK_EX | LOCK_NB), 0);
  ::close(other);
  ::close(master);
  ::close(slave);
}

TEST(LabLock, TheLabsEndpointsAreItsSupplyUnitsAndBothInstruments) {
  LabConfig c;
  c.supply.link.kind = ModbusLinkConfig::Kind::tcp;
  c.supply.link.tcp = {"10.0.0.5", 502};
  c.supply.channels[0].unit_id = 1;
  c.supply.channels[1].unit_id = 2;
  c.supply.channels[2].unit_id = 1;
  c.sensors.front().bridge.serial.path = "/dev/ttyUSB0";
  c.reference.serial.path = "tcp://10.0.0.6:4001";
  std::vector<std::string> keys;
  for (const auto& e : lab_endpoints(c)) keys.push_back(e.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"tcp:10.0.0.5:502:1", "tcp:10.0.0.5:502:2", "serial:/dev/ttyUSB0",
                                            "tcp:10.0.0.6:4001"}));
  c.supply.link.kind = ModbusLinkConfig::Kind::rtu;
  c.supply.link.rtu.device = "/dev/ttyUSB1";
  EXPECT_EQ(lab_endpoints(c).front().key(), "serial:/dev/ttyUSB1");
}

}  // namespace

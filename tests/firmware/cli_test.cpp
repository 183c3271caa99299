// `helmcal check` and `helmcal read sensor` against the bridge firmware in simavr
// (helmcal-avr-bridge), the rest of the lab from `helmcal simulate`: the lab config points the
// sensor at the emulated Arduino's pty, through a by-id style link, as a real lab would.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

pid_t spawn(const std::string& binary, const std::vector<std::string>& args, const fs::path& output) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(output.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    const int null_in = ::open("/dev/null", O_RDONLY);
    ::dup2(null_in, 0);
    std::vector<std::string> copy = args;
    std::vector<char*> argv{const_cast<char*>(binary.c_str())};
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(binary.c_str(), argv.data());
    ::_exit(127);
  }
  return pid;
}

int wait_for(pid_t pid, std::chrono::milliseconds limit) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  int status = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    if (::waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    std::this_thread::sleep_for(10ms);
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &status, 0);
  return -1;
}

void stop(pid_t& pid) {
  if (pid > 0) {
    ::kill(pid, SIGTERM);
    wait_for(pid, 5s);
  }
  pid = -1;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

bool wait_until_exists(const std::vector<fs::path>& files, std::chrono::seconds limit) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < deadline) {
    bool all = true;
    for (const auto& f : files) all = all && fs::exists(f);
    if (all) return true;
    std::this_thread::sleep_for(20ms);
  }
  return false;
}

class CliOnTheEmulatedFirmware : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() / ("helmcal-fw-cli-" + std::to_string(::getpid()) + "-" + std::to_string(++n));
    fs::create_directories(dir);
    sim = spawn(HELMCAL_BINARY, {"simulate", "--write-config", (dir / "sim.yaml").string(), "--endpoints",
                                 (dir / "endpoints.json").string()},
                dir / "simulate.out");
    ASSERT_TRUE(wait_until_exists({dir / "sim.yaml", dir / "endpoints.json"}, 30s)) << slurp(dir / "simulate.out");
  }
  void TearDown() override {
    stop(bridge);
    stop(sim);
    fs::remove_all(dir);
  }
  // The emulated Arduino with `chip` on its bus, and a lab config whose sensor is it.
  std::string start_bridge(const std::string& chip) {
    const fs::path link = dir / "usb-Arduino_Nano_HMC5883L-if00-port0";
    bridge = spawn(HELMCAL_AVR_BRIDGE, {"--chip", chip, "--field-ut", "20", "1.5", "43.5", "--link", link.string()},
                   dir / "bridge.out");
    EXPECT_TRUE(wait_until_exists({link}, 30s)) << slurp(dir / "bridge.out");
    std::ifstream in(dir / "endpoints.json");
    const std::string sim_sensor = nlohmann::json::parse(in).at("sensor").get<std::string>();
    std::string lab = slurp(dir / "sim.yaml");
    const auto at = lab.find(sim_sensor);
    EXPECT_NE(at, std::string::npos) << lab;
    lab.replace(at, sim_sensor.size(), link.string());
    std::ofstream(dir / "lab.yaml") << lab;
    return (dir / "lab.yaml").string();
  }
  struct Result {
    int code;
    std::string output;
  };
  Result run(const std::vector<std::string>& args) {
    const fs::path out = dir / ("run" + std::to_string(++runs) + ".out");
    const int code = wait_for(spawn(HELMCAL_BINARY, args, out), 60s);
    return {code, slurp(out)};
  }

  static inline int n = 0;
  fs::path dir;
  pid_t sim = -1;
  pid_t bridge = -1;
  int runs = 0;
};

TEST_F(CliOnTheEmulatedFirmware, CheckAndReadSensorPass) {
  const std::string lab = start_bridge("hmc5883l");
  const auto check = run({"check", "--config", lab, "--samples", "5"});
  EXPECT_EQ(check.code, 0) << check.output;
  EXPECT_NE(check.output.find("HMC5883L-BRIDGE 1.0 CHIP=H43"), std::string::npos) << check.output;
  const auto read = run({"read", "sensor", "--config", lab, "--count", "3"});
  EXPECT_EQ(read.code, 0) << read.output;
  // 20, 1.5, 43.5 uT at 1090 LSb/Ga: 218, 16, 474 counts, printed back in uT.
  EXPECT_NE(read.output.find("20.0"), std::string::npos) << read.output;
  EXPECT_NE(read.output.find("43.48"), std::string::npos) << read.output;
}

TEST_F(CliOnTheEmulatedFirmware, CheckNamesAQmc5883lBoard) {
  const std::string lab = start_bridge("qmc5883l");
  const auto check = run({"check", "--config", lab, "--samples", "3"});
  EXPECT_EQ(check.code, 1) << check.output;
  EXPECT_NE(check.output.find("QMC5883L at 0x0D"), std::string::npos) << check.output;
  EXPECT_NE(check.output.find("use a board that carries one"), std::string::npos) << check.output;
}

}  // namespace

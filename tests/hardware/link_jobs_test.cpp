// LinkJobs: the jobs of different links run at once, each link's in the order given, and a failure
// on one link is rethrown only after the other links' jobs have run.
#include <gtest/gtest.h>

#include <chrono>
#include <future>
#include <stdexcept>
#include <string>
#include <vector>

#include "hardware/modbus/link_jobs.hpp"

namespace helmcal::link_jobs {

using namespace std::chrono_literals;

// Each of two links waits for the other's job to have started: that can only finish if both run
// at once. (The wait is bounded so that a serial run fails instead of hanging.)
TEST(LinkJobs, JobsOfDifferentLinksRunAtOnce) {
  std::promise<void> x_started;
  std::promise<void> y_started;
  auto x_seen = x_started.get_future();
  auto y_seen = y_started.get_future();
  bool x_saw_y = false;
  bool y_saw_x = false;
  hardware::LinkJobs jobs;
  jobs.add("x", [&] {
    x_started.set_value();
    x_saw_y = y_seen.wait_for(5s) == std::future_status::ready;
  });
  jobs.add("y", [&] {
    y_started.set_value();
    y_saw_x = x_seen.wait_for(5s) == std::future_status::ready;
  });
  jobs.run();
  EXPECT_TRUE(x_saw_y);
  EXPECT_TRUE(y_saw_x);
}

TEST(LinkJobs, OneLinksJobsRunInOrder) {
  std::vector<int> order;
  hardware::LinkJobs jobs;
  for (int k = 0; k < 5; ++k) jobs.add("relay", [&order, k] { order.push_back(k); });
  jobs.run();
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3, 4}));
}

TEST(LinkJobs, AFailureEndsItsLinkAndIsRethrownAfterTheOthersRan) {
  bool y_ran = false;
  bool x_second_ran = false;
  hardware::LinkJobs jobs;
  jobs.add("x", [] { throw std::runtime_error("x unplugged"); });
  jobs.add("x", [&] { x_second_ran = true; });
  jobs.add("y", [&] { y_ran = true; });
  try {
    jobs.run();
    FAIL() << "the failure was lost";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "x unplugged");
  }
  EXPECT_TRUE(y_ran) << "another link's job was not run";
  EXPECT_FALSE(x_second_ran) << "a failed link's later job ran";
}

}  // namespace helmcal::link_jobs

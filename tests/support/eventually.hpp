#pragma once
// A bounded condition wait for tests, in place of a fixed sleep: it returns as soon as `done()`
// holds, so a fast machine does not pay for a slow one's margin, and a condition that never comes
// is a plain false after `within`, never a hang. Where the code under test takes a Clock, a
// ManualClock is better still: no waiting at all.
#include <chrono>
#include <thread>

namespace helmcal::testing {

template <typename Done>
bool eventually(Done done, std::chrono::milliseconds within = std::chrono::seconds(5)) {
  const auto deadline = std::chrono::steady_clock::now() + within;
  while (!done()) {
    if (std::chrono::steady_clock::now() >= deadline) return done();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

}  // namespace helmcal::testing

#pragma once
// Requests for several links at once: the jobs of one link run in the order given, on one strand;
// each link has its own strand, so a step that writes or reads every unit costs the slowest link's
// time, not the sum (three Riden units, each on its own serial port, each paced). A ModbusLink is
// used by one strand only, as it needs (one context, one thread at a time).
#include <functional>
#include <string>
#include <vector>

namespace helmcal::hardware {

class LinkJobs {
 public:
  void add(const std::string& link, std::function<void()> job);
  // Runs every job and returns once all strands have ended. A job that throws ends its strand
  // (the later jobs of that link are not run); the other strands run on, and then the first
  // failure (in the order the strands were first named) is rethrown.
  void run();

 private:
  struct Strand {
    std::string link;
    std::vector<std::function<void()>> jobs;
  };
  std::vector<Strand> strands_;
};

}  // namespace helmcal::hardware

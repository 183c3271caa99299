#include "hardware/modbus/link_jobs.hpp"

#include <exception>
#include <future>

namespace helmcal::hardware {

void LinkJobs::add(const std::string& link, std::function<void()> job) {
  for (Strand& s : strands_) {
    if (s.link == link) {
      s.jobs.push_back(std::move(job));
      return;
    }
  }
  strands_.push_back({link, {std::move(job)}});
}

void LinkJobs::run() {
  auto run_strand = [](Strand& s) {
    for (auto& job : s.jobs) job();
  };
  std::vector<std::exception_ptr> failed(strands_.size());
  std::vector<std::future<void>> others;
  // The first strand runs on the caller's thread: one link (most supplies) starts no thread.
  for (std::size_t k = 1; k < strands_.size(); ++k) {
    others.push_back(std::async(std::launch::async, [&, k] { run_strand(strands_[k]); }));
  }
  if (!strands_.empty()) {
    try {
      run_strand(strands_[0]);
    } catch (...) {
      failed[0] = std::current_exception();
    }
  }
  for (std::size_t k = 0; k < others.size(); ++k) {
    try {
      others[k].get();
    } catch (...) {
      failed[k + 1] = std::current_exception();
    }
  }
  strands_.clear();
  for (const auto& f : failed) {
    if (f) std::rethrow_exception(f);
  }
}

}  // namespace helmcal::hardware

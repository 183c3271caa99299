// resume's repair of measurements.csv from the journal: the csv is appended without a sync, so
// it may hold unconfirmed rows (a kill between the two appends) or lack confirmed ones (a power
// cut); after the repair it holds exactly the confirmed rows, byte for byte.
#include "sequencer/measurements_repair.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/error.hpp"
#include "tests/support/temp_dir.hpp"

namespace helmcal::sequencer {
namespace {

namespace fs = std::filesystem;

const std::string kHeader = "# helmcal measurements\norientation,point\n";
const std::string kRows[3] = {"initial,0\ninitial,0\n", "initial,1\ninitial,1\n", "initial,2\ninitial,2\n"};

class MeasurementsRepair : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = (scratch_.path() / "measurements.csv").string();
    // The journal of three confirmed points after the header.
    journal_.csv_bytes = kHeader.size();
    for (long p = 0; p < 3; ++p) {
      journal_.csv_bytes += kRows[p].size();
      journal_.points.push_back({4, "initial", p, journal_.csv_bytes, kRows[p]});
    }
    confirmed_ = kHeader + kRows[0] + kRows[1] + kRows[2];
  }
  void write(const std::string& text) { std::ofstream(path_, std::ios::binary) << text; }
  std::string read() const {
    std::ifstream in(path_, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  test_support::TempDir scratch_{"repair"};
  std::string path_;
  JournalSummary journal_;
  std::string confirmed_;
};

TEST_F(MeasurementsRepair, UnconfirmedRowsAreCut) {
  write(confirmed_ + "initial,3\nini");
  repair_measurements(path_, journal_);
  EXPECT_EQ(read(), confirmed_);
}

TEST_F(MeasurementsRepair, LostRowsComeBackFromTheJournal) {
  for (const std::size_t kept : {confirmed_.size() - 1, kHeader.size() + kRows[0].size() + 3, kHeader.size()}) {
    write(confirmed_.substr(0, kept));
    repair_measurements(path_, journal_);
    EXPECT_EQ(read(), confirmed_) << "csv cut to " << kept << " bytes";
  }
}

TEST_F(MeasurementsRepair, AWholeCsvIsLeftAlone) {
  write(confirmed_);
  repair_measurements(path_, journal_);
  EXPECT_EQ(read(), confirmed_);
}

TEST_F(MeasurementsRepair, WhatTheJournalCannotRestoreIsRefused) {
  write(kHeader.substr(0, 5));  // the header itself is gone: it is not in the journal
  EXPECT_THROW(repair_measurements(path_, journal_), InputError);
  fs::remove(path_);
  EXPECT_THROW(repair_measurements(path_, journal_), InputError);
  // A journal from before points carried their rows cannot restore them either.
  for (auto& p : journal_.points) p.csv_rows.reset();
  write(kHeader + kRows[0]);
  EXPECT_THROW(repair_measurements(path_, journal_), InputError);
}

}  // namespace
}  // namespace helmcal::sequencer

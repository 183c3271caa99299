#include "common/durable_file.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/error.hpp"
#include "tests/support/temp_dir.hpp"

namespace helmcal {
namespace {

namespace fs = std::filesystem;

class DurableFile : public ::testing::Test {
 protected:
  // A test takes the write permission away: give it back, so that the folder can go.
  void TearDown() override { fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add); }
  static std::string read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  std::size_t entries() const { return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir_), {})); }
  test_support::TempDir scratch_{"durable"};
  fs::path dir_ = scratch_.path();
};

TEST_F(DurableFile, AtomicWriteReplacesAndLeavesNoTemporary) {
  const fs::path p = dir_ / "report.html";
  write_file_atomically(p, "old");
  write_file_atomically(p, "new content");
  EXPECT_EQ(read(p), "new content");
  EXPECT_EQ(entries(), 1u);
}

TEST_F(DurableFile, FailedAtomicWriteKeepsTheOldFileAndRemovesItsTemporary) {
  const fs::path p = dir_ / "calibration.json";
  write_file_atomically(p, "old");
  // A folder in the way of the rename: the temporary is written, then the rename fails.
  const fs::path blocked = dir_ / "blocked";
  fs::create_directories(blocked / "child");
  EXPECT_THROW(write_file_atomically(blocked, "x"), JobError);
  EXPECT_TRUE(fs::is_directory(blocked));
  EXPECT_EQ(read(p), "old");
  EXPECT_EQ(entries(), 2u) << "a temporary was left behind";
  EXPECT_THROW(write_file_atomically(dir_ / "missing" / "f.txt", "x"), JobError);
}

TEST_F(DurableFile, AppendReportsTheSizeAndTruncateCuts) {
  const std::string p = (dir_ / "journal.jsonl").string();
  {
    AppendFile f(p);
    EXPECT_EQ(f.append_synced("abc\n"), 4u);
    EXPECT_EQ(f.append_unsynced("de\n"), 7u);
    f.sync();
    EXPECT_EQ(f.size(), 7u);
  }
  AppendFile again(p);  // appends after what is there
  EXPECT_EQ(again.append_synced("f\n"), 9u);
  truncate_file(p, 4);
  EXPECT_EQ(read(p), "abc\n");
  EXPECT_THROW(AppendFile((dir_ / "missing" / "x").string()), JobError);
}

}  // namespace
}  // namespace helmcal

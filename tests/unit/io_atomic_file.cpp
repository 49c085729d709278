// AtomicFile: the written bytes have no name on disk until commit(), so a tool killed (SIGKILL,
// which no handler sees) while it writes leaves nothing, not even `<target>.tmp.<pid>`. The
// SLURM test's killed run found that a named temporary file outlived the kill.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "io/atomic_file.hpp"

using namespace dembreak;
namespace fs = std::filesystem;

namespace {
fs::path fresh_folder(const std::string& name) {
  const auto dir = fs::temp_directory_path() / ("dembreak_atomic_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}
int entries(const fs::path& dir) { return static_cast<int>(std::distance(fs::directory_iterator(dir), {})); }
/// Whether the folder's file system makes unnamed files, asked of the kernel, not of AtomicFile.
bool has_o_tmpfile(const fs::path& dir) {
  const int fd = ::open(dir.c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0644);
  if (fd < 0) return false;
  ::close(fd);
  return true;
}
std::string contents(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}
}  // namespace

TEST(AtomicFile, WrittenBytesHaveNoNameUntilCommit) {
  const auto dir = fresh_folder("unnamed");
  if (!has_o_tmpfile(dir)) GTEST_SKIP() << dir << ": the file system has no O_TMPFILE; a named temporary file is used";
  AtomicFile out((dir / "impact.h5").string());
  out.write("first");
  EXPECT_TRUE(out.unnamed());
  EXPECT_EQ(entries(dir), 0);
  out.write("second");  // replaces the first
  EXPECT_EQ(entries(dir), 0);
  out.commit();
  EXPECT_EQ(entries(dir), 1);
  EXPECT_EQ(contents(dir / "impact.h5"), "second");
}

TEST(AtomicFile, CommitReplacesTheTargetAndLeavesNoTemporaryFile) {
  const auto dir = fresh_folder("replace");
  const auto target = dir / "size_distribution.json";
  std::ofstream(target) << "old";
  {
    AtomicFile out(target.string());
    out.write("new");
    EXPECT_EQ(contents(target), "old");  // the old file stays whole until the rename
    out.commit();
  }
  EXPECT_EQ(entries(dir), 1);
  EXPECT_EQ(contents(target), "new");
}

TEST(AtomicFile, AKillBeforeCommitLeavesNothing) {
  const auto dir = fresh_folder("killed");
  if (!has_o_tmpfile(dir)) GTEST_SKIP() << dir << ": the file system has no O_TMPFILE; a kill leaves <target>.tmp.<pid>";
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {  // the writer: 16 MiB written and synced, then killed as SLURM kills a task
    AtomicFile out((dir / "impact.checkpoint.h5").string());
    out.write(std::string(16 << 20, 'x'));
    ::raise(SIGKILL);
    ::_exit(0);  // not reached
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  EXPECT_EQ(entries(dir), 0) << "a killed writer left " << fs::directory_iterator(dir)->path();
}

TEST(AtomicFile, AnUncommittedFileIsRemoved) {
  const auto dir = fresh_folder("dropped");
  {
    AtomicFile out((dir / "fragments.h5").string());
    out.write("partial");
  }
  EXPECT_EQ(entries(dir), 0);
}

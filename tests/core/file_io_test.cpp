// Files as the framework reads and guards them: only regular files are read (a FIFO would block
// forever), names from configs stay inside their folder, and a results folder is written by one
// run at a time (a second fails at once naming the first; a dead holder's lock is taken over).

#include "core/formats/file_io.hpp"
#include "core/formats/file_lock.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <string>

#include "core/formats/npy.hpp"  // FormatError
#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

TEST(FileIo, OnlyRegularFilesAreRead) {
  testing::TempDir dir;
  ASSERT_EQ(::mkfifo((dir / "pipe").c_str(), 0600), 0);
  OCCLOOP_EXPECT_THROW_WITH(readFileText(dir / "pipe"), FormatError, "pipe", "not a regular file");
  OCCLOOP_EXPECT_THROW_WITH(readFileText(dir.path()), FormatError, "not a regular file");
  OCCLOOP_EXPECT_THROW_WITH(readFileText(dir / "absent"), FormatError, "absent", "cannot open");
  testing::writeText(dir / "x.txt", "abc");
  EXPECT_EQ(readFileText(dir / "x.txt"), "abc");
}

TEST(FileIo, SafeNamesStayInTheirFolder) {
  for (const char* ok : {"v1.0-synth", "a_b", "x.y-z"}) EXPECT_TRUE(isSafeFileName(ok)) << ok;
  for (const char* bad : {"", ".", "..", "../x", "a/b", "/abs", "a b", "x\\y"}) EXPECT_FALSE(isSafeFileName(bad)) << bad;
  // A name from data joins its folder only when it is safe; otherwise the error names what it is.
  EXPECT_EQ(childPath("out/rows", "abc.npz", "sample token"), std::filesystem::path("out/rows/abc.npz"));
  OCCLOOP_EXPECT_THROW_WITH(childPath("out/rows", "../../../tmp/x.npz", "sample token"), FormatError,
                            "sample token '../../../tmp/x.npz' cannot name a file inside out/rows");
}

// The holder runs in a child process: the parent's attempt fails at once naming the child's pid;
// once the child has died without unlocking, the parent takes the lock over.
TEST(OutputFolderLock, ASecondRunFailsAtOnceAndADeadHoldersLockIsTakenOver) {
  testing::TempDir dir;
  int ready[2], release[2];
  ASSERT_EQ(::pipe(ready), 0);
  ASSERT_EQ(::pipe(release), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const OutputFolderLock lock(dir / "out", "synth");
    char c = 'x';
    (void)!::write(ready[1], &c, 1);
    (void)!::read(release[0], &c, 1);
    ::_exit(0);  // dies holding the lock: no destructor runs
  }
  char c = 0;
  ASSERT_EQ(::read(ready[0], &c, 1), 1);
  const std::string holder = "pid " + std::to_string(child) + ", occloop synth";
  OCCLOOP_EXPECT_THROW_WITH(OutputFolderLock(dir / "out", "openloop"), std::runtime_error, "is in use by another run",
                            holder.c_str());
  (void)!::write(release[1], &c, 1);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_NO_THROW(OutputFolderLock(dir / "out", "openloop"));
  ::close(ready[0]);
  ::close(ready[1]);
  ::close(release[0]);
  ::close(release[1]);
}

}  // namespace
}  // namespace occloop

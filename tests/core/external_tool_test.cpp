// Running external programs: quoting, PATH lookup, failures that quote the program's output, and
// a program fed through its standard input.

#include "core/process/external_tool.hpp"

#include <gtest/gtest.h>

#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

TEST(ExternalTool, QuotesFindsAndReportsFailures) {
  testing::TempDir dir;
  EXPECT_EQ(shellQuote("it's"), "'it'\\''s'");
  EXPECT_FALSE(findOnPath("sh").empty());
  EXPECT_TRUE(findOnPath("no-such-program-here").empty());
  // The tool's own output goes to the log; a program that writes a file does so inside its shell.
  runExternalTool("sh -c " + shellQuote("echo 'a b' > " + shellQuote((dir / "out.txt").string())), dir / "log", "echo");
  EXPECT_EQ(testing::readText(dir / "out.txt"), "a b\n");
  OCCLOOP_EXPECT_THROW_WITH(runExternalTool("echo broken-thing; exit 3", dir / "log", "the tool"), std::runtime_error,
                            "the tool failed (exit 3)", "broken-thing");
}

TEST(ExternalTool, FeedsTheStandardInput) {
  testing::TempDir dir;
  runExternalTool("cat", dir / "log", "cat", [](std::FILE* in) { std::fputs("fed\n", in); });
  EXPECT_EQ(testing::readText(dir / "log"), "fed\n");  // cat's output, in the log
  OCCLOOP_EXPECT_THROW_WITH(runExternalTool("cat > /dev/null; exit 2", dir / "log", "cat", [](std::FILE*) {}),
                            std::runtime_error, "exit 2");
}

}  // namespace
}  // namespace occloop

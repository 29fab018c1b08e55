// ReadTextFile: the bytes of a regular file, or the reason in words (the errno text).
#include "model/text_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace ccert::model {
namespace {

namespace fs = std::filesystem;

fs::path FreshDir() {
  const fs::path dir = fs::temp_directory_path() / ("ccert_text_file_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(ReadTextFile, ReadsARegularFileWhole) {
  const fs::path file = FreshDir() / "a.txt";
  std::ofstream(file, std::ios::binary) << std::string("line\n\0bytes", 11);
  std::string why;
  const std::optional<std::string> text = ReadTextFile(file.string(), &why);
  ASSERT_TRUE(text.has_value()) << why;
  EXPECT_EQ(*text, std::string("line\n\0bytes", 11));
}

TEST(ReadTextFile, SaysWhyAFileCannotBeRead) {
  const fs::path dir = FreshDir();
  std::string why;
  EXPECT_FALSE(ReadTextFile((dir / "none.txt").string(), &why));
  EXPECT_EQ(why, "No such file or directory");
  EXPECT_FALSE(ReadTextFile((dir / "none" / "x.txt").string(), &why));
  EXPECT_EQ(why, "No such file or directory");
  std::ofstream(dir / "file") << "x";
  EXPECT_FALSE(ReadTextFile((dir / "file" / "x.txt").string(), &why));
  EXPECT_EQ(why, "Not a directory");
  EXPECT_FALSE(ReadTextFile(dir.string(), &why));
  EXPECT_EQ(why, "is a directory");
  EXPECT_FALSE(ReadTextFile("/dev/zero", &why));
  EXPECT_EQ(why, "not a regular file (a device, a FIFO or a socket)");
  const fs::path fifo = dir / "fifo";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_FALSE(ReadTextFile(fifo.string(), &why));  // never opened: does not block
  EXPECT_EQ(why, "not a regular file (a device, a FIFO or a socket)");
}

TEST(ReadTextFile, RefusesAFileLargerThanTheLimit) {
  const fs::path file = FreshDir() / "big.txt";
  std::ofstream(file) << "0123456789";
  std::string why;
  EXPECT_FALSE(ReadTextFile(file.string(), &why, 9));
  EXPECT_EQ(why, "the file has 10 bytes, more than the 9 allowed");
  EXPECT_TRUE(ReadTextFile(file.string(), &why, 10));
}

TEST(ReadTextFile, SaysPermissionDeniedWhenTheFileIsNotReadable) {
  if (geteuid() == 0) GTEST_SKIP() << "root reads every file";
  const fs::path file = FreshDir() / "secret.txt";
  std::ofstream(file) << "x";
  fs::permissions(file, fs::perms::none);
  std::string why;
  EXPECT_FALSE(ReadTextFile(file.string(), &why));
  EXPECT_EQ(why, "Permission denied");
}

}  // namespace
}  // namespace ccert::model

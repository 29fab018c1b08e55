// `ccert verify-cert` reads only a regular file: a device (/dev/zero) or a FIFO is refused at
// once with a located error (exit 2), never read or waited on; a missing file or a directory
// is refused saying why (the errno text).
#include <sys/stat.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>

#include "analyzer/verdict.h"
#include "cli/commands.h"
#include "tests/reports/report_samples.h"

namespace ccert::cli {
namespace {

namespace testing = reports::testing;

class VerifyCert : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::FreshDir("cli_verify_cert");
    testing::WriteText(dir_ + "/case.yaml", testing::kCompatibleCase);
  }
  // Runs verify-cert on the case and `certificate`; returns the exit code.
  int Verify(const std::string& certificate) {
    return RunVerifyCert(dir_ + "/case.yaml", certificate, out_, err_);
  }
  std::string dir_;
  std::ostringstream out_, err_;
};

TEST_F(VerifyCert, RefusesADeviceWithoutReadingIt) {
  EXPECT_EQ(Verify("/dev/zero"), analyzer::kExitBadInput);
  EXPECT_NE(err_.str().find("/dev/zero:1:1: error: cannot read the certificate file: not a "
                            "regular file (a device, a FIFO or a socket)\n"),
            std::string::npos)
      << err_.str();
}

TEST_F(VerifyCert, RefusesAFifoWithoutWaitingOnIt) {
  const std::string fifo = dir_ + "/cert.fifo";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(Verify(fifo), analyzer::kExitBadInput);
  EXPECT_NE(err_.str().find("cert.fifo:1:1: error: cannot read the certificate file: not a "
                            "regular file"),
            std::string::npos)
      << err_.str();
}

TEST_F(VerifyCert, RefusesAMissingFile) {
  EXPECT_EQ(Verify(dir_ + "/none.txt"), analyzer::kExitBadInput);
  EXPECT_NE(err_.str().find("none.txt:1:1: error: cannot read the certificate file: No such "
                            "file or directory\n"),
            std::string::npos)
      << err_.str();
}

TEST_F(VerifyCert, SaysADirectoryIsADirectory) {
  EXPECT_EQ(Verify(dir_), analyzer::kExitBadInput);
  EXPECT_EQ(err_.str(), dir_ + ":1:1: error: cannot read the certificate file: is a directory\n");
}

TEST_F(VerifyCert, SaysWhyAMissingCaseFileCannotBeRead) {
  EXPECT_EQ(RunVerifyCert(dir_ + "/none.yaml", dir_ + "/cert.txt", out_, err_),
            analyzer::kExitBadInput);
  EXPECT_EQ(err_.str(),
            dir_ + "/none.yaml: error: cannot read case file: No such file or directory\n");
}

TEST_F(VerifyCert, ReadsARegularFile) {
  testing::WriteText(dir_ + "/cert.txt", "ccert-certificate 1\n");
  EXPECT_EQ(Verify(dir_ + "/cert.txt"), analyzer::kExitBadInput);  // the old format
  EXPECT_NE(err_.str().find("cert.txt:1:1: error: expected `ccert-certificate 3`"),
            std::string::npos)
      << err_.str();
}

}  // namespace
}  // namespace ccert::cli

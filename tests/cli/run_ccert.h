// Runs the built `ccert` binary (CCERT_BINARY_DIR/bin/ccert) from the source directory, so
// that paths in its messages are relative, and captures its exit code, stdout and stderr.
// For the tests of tests/cli/ that go through the binary.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace ccert::cli::testing {

struct RunResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

// `ccert ARGS` (ARGS as a shell would split them) in CCERT_SOURCE_DIR, with `env` (e.g.
// "GITHUB_ACTIONS=true") in front.
inline RunResult RunCcert(const std::string& args, const std::string& env = "") {
  static int counter = 0;
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("ccert_cli_test_" + std::to_string(::getpid()) +
                                                    "_" + std::to_string(counter++));
  fs::create_directories(dir);
  const fs::path out = dir / "out.txt";
  const fs::path err = dir / "err.txt";
  const std::string command = "cd '" CCERT_SOURCE_DIR "' && " + env +
                              " '" CCERT_BINARY_DIR "/bin/ccert' " + args + " >'" + out.string() +
                              "' 2>'" + err.string() + "'";
  const int status = std::system(command.c_str());
  RunResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = ReadFile(out);
  result.err = ReadFile(err);
  fs::remove_all(dir);
  return result;
}

}  // namespace ccert::cli::testing

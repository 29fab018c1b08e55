#include "model/text_file.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

namespace ccert::model {

std::optional<std::string> ReadTextFile(const std::string& path, std::string* why,
                                        std::uintmax_t max_bytes) {
  struct stat status {};
  if (::stat(path.c_str(), &status) != 0) {
    *why = std::strerror(errno);
    return std::nullopt;
  }
  if (S_ISDIR(status.st_mode)) {
    *why = "is a directory";
    return std::nullopt;
  }
  if (!S_ISREG(status.st_mode)) {
    *why = "not a regular file (a device, a FIFO or a socket)";
    return std::nullopt;
  }
  const auto size = static_cast<std::uintmax_t>(status.st_size);
  if (size > max_bytes) {
    *why = "the file has " + std::to_string(size) + " bytes, more than the " +
           std::to_string(max_bytes) + " allowed";
    return std::nullopt;
  }
  errno = 0;
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"),
                                                             &std::fclose);
  if (!file) {
    *why = errno != 0 ? std::strerror(errno) : "cannot open";
    return std::nullopt;
  }
  std::string text;
  char buffer[1 << 16];
  while (true) {
    const size_t got = std::fread(buffer, 1, sizeof buffer, file.get());
    text.append(buffer, got);
    if (text.size() > max_bytes) {
      *why = "the file grew beyond the " + std::to_string(max_bytes) + " bytes allowed";
      return std::nullopt;
    }
    if (got < sizeof buffer) break;
  }
  if (std::ferror(file.get())) {
    *why = std::strerror(errno != 0 ? errno : EIO);
    return std::nullopt;
  }
  return text;
}

}  // namespace ccert::model

// Reading an input file whole, with the reason in words when it cannot be read (the errno
// text: "No such file or directory", "Permission denied"), for the loaders' and the CLI's
// located errors. Depends on nothing but the standard library.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace ccert::model {

/// The bytes of the regular file at `path`, at most `max_bytes` of them. Otherwise nullopt
/// and `*why` says why, without the path: the system's text for errno ("No such file or
/// directory", "Permission denied"), "is a directory", "not a regular file (a device, a FIFO
/// or a socket)" (never opened, so it can neither block nor run on), or "the file has N
/// bytes, more than the M allowed". `why` may not be null.
std::optional<std::string> ReadTextFile(const std::string& path, std::string* why,
                                        std::uintmax_t max_bytes = std::uintmax_t{1} << 30);

}  // namespace ccert::model

// Bad user input (files, keys, names, sizes) is reported by throwing
// InputError with a message that names the offending file, field, joint or
// link. Numerical failure is never an exception: it is a status in a result.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

namespace rcmik {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws InputError for a path a loader cannot read to its end: a directory
// (it opens as a stream on Linux and throws at the first read) or a device
// (/dev/zero reads forever; a helper's sweep: bad_alloc or a hang). Pipes
// and regular files pass. `what` names the expected file, e.g. "a CSV file".
inline void RequireReadableFile(const std::string& file, const std::string& what) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(file, ec);
  if (fs::is_directory(status)) throw InputError(file + ": is a directory, not " + what);
  if (fs::is_character_file(status) || fs::is_block_file(status)) {
    throw InputError(file + ": is a device, not " + what);
  }
}

}  // namespace rcmik

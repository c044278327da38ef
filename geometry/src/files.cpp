// Checked writes (files.hpp).
#include "nhdiff/geometry/files.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "nhdiff/geometry/types.hpp"

namespace nhdiff {

bool is_special_file(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode);
}

void write_file_checked(const std::string& what, const std::string& path,
                        const std::string& contents) {
  if (path.empty()) throw InputError(what + ": the path is empty");
  auto fail = [&](const std::string& target, int err) {
    throw InputError(what + ": writing '" + target + "' failed: " + std::strerror(err));
  };
  auto write_all = [&](const std::string& target, const char* mode) {
    std::FILE* f = std::fopen(target.c_str(), mode);
    if (!f)
      throw InputError(what + ": cannot open '" + target +
                       "' for writing: " + std::strerror(errno));
    errno = 0;
    const bool wrote = std::fwrite(contents.data(), 1, contents.size(), f) == contents.size();
    int err = errno;
    const bool flushed = std::fflush(f) == 0;
    if (!err) err = errno;
    const bool closed = std::fclose(f) == 0;
    if (!err) err = errno;
    return (wrote && flushed && closed) ? 0 : (err ? err : EIO);
  };
  if (is_special_file(path)) {  // a device or pipe: in place, never renamed over
    if (const int err = write_all(path, "w")) fail(path, err);
    return;
  }
  static std::atomic<unsigned> serial{0};
  const std::string tmp = path + ".tmp." + std::to_string(static_cast<long>(::getpid())) + "." +
                          std::to_string(serial.fetch_add(1));
  if (const int err = write_all(tmp, "w")) {
    std::remove(tmp.c_str());
    fail(path, err);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    fail(path, err);
  }
}

}  // namespace nhdiff

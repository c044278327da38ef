#pragma once
// Shared by the CLI tests: run the built `nhdiff` with arguments and
// capture its exit status and output.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace nhdiff_cli_test {

struct RunResult {
  int status;
  std::string out;
};

/// Runs `nhdiff ARGS`; stderr is dropped unless merge_stderr.
inline RunResult run(const std::string& args, bool merge_stderr = false) {
  std::string cmd =
      std::string(NHDIFF_BINARY) + " " + args + (merge_stderr ? " 2>&1" : " 2>/dev/null");
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
  int st = pclose(p);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

/// Runs `nhdiff ARGS` under a file-size limit of 512 bytes (ulimit -f 1;
/// SIGXFSZ ignored, so a write past it fails with EFBIG instead of killing
/// the run), with `env` set before it; stdout and stderr together.
inline RunResult run_file_size_limited(const std::string& args, const std::string& env = "") {
  const std::string cmd = "sh -c \"trap '' XFSZ; ulimit -f 1; " + env + (env.empty() ? "" : " ") +
                          std::string(NHDIFF_BINARY) + " " + args + "\" 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  if (!p) return {-1, out};
  std::array<char, 512> buf{};
  for (size_t n; (n = fread(buf.data(), 1, buf.size(), p)) > 0;) out.append(buf.data(), n);
  const int st = pclose(p);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

/// Number of lines of s.
inline int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

}  // namespace nhdiff_cli_test

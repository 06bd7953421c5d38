#pragma once
// Shell commands from tests: an argument quoted for /bin/sh, a command line from an argument
// vector, the exit status of std::system (-1 when the command did not exit normally).
#include <sys/wait.h>

#include <cstdlib>
#include <string>
#include <vector>

namespace icedem::test {

inline std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'')
      q += "'\\''";
    else
      q += c;
  }
  return q + "'";
}

/// The words quoted and joined by spaces.
inline std::string command_line(const std::vector<std::string>& words) {
  std::string cmd;
  for (const auto& w : words) {
    if (!cmd.empty()) cmd += ' ';  // (not " " + quote(w): GCC 12 reports a false -Wrestrict)
    cmd += quote(w);
  }
  return cmd;
}

inline int exit_status(const std::string& cmd) {
  const int st = std::system(cmd.c_str());
  if (st == -1 || !WIFEXITED(st)) return -1;
  return WEXITSTATUS(st);
}

}  // namespace icedem::test

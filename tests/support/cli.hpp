#pragma once
// Runs the softdrone binary (SOFTDRONE_CLI) as a child process and captures its output.
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "support/temp_dir.hpp"

namespace softdrone::test {

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

// Runs `softdrone ARGS` (ARGS already shell-quoted where needed), with the environment
// assignments ENV ("NAME=value ...") in front of it.
inline CliResult run_cli(const std::string& args, const std::string& env = "") {
  const TempDir dir("softdrone_cli");
  const auto out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string command = env + " '" + SOFTDRONE_CLI + "' " + args + " >'" + out.string() +
                              "' 2>'" + err.string() + "'";
  const int status = std::system(command.c_str());
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  const auto slurp = [](const std::filesystem::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  };
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

}  // namespace softdrone::test

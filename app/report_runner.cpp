#include "report_runner.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <vector>

extern char** environ;

namespace ddmr::app {

std::string report_script_path() {
  if (const char* env = std::getenv("DDMR_REPORT_SCRIPT"); env != nullptr && *env != '\0') {
    return env;
  }
  for (const char* candidate : {DDMR_SOURCE_REPORT_SCRIPT, DDMR_INSTALLED_REPORT_SCRIPT}) {
    if (access(candidate, R_OK) == 0) {
      return candidate;
    }
  }
  return DDMR_SOURCE_REPORT_SCRIPT;
}

int run_report(const std::string& csv_path, const std::string& out_dir, const std::string& title) {
  const std::string script = report_script_path();
  // Debian's interpreter, which python3-matplotlib installs into.
  std::vector<std::string> args{"/usr/bin/python3", script, csv_path, "--out", out_dir};
  if (!title.empty()) {
    args.push_back("--title");
    args.push_back(title);
  }
  std::vector<char*> argv;
  for (auto& a : args)
    argv.push_back(a.data());
  argv.push_back(nullptr);
  std::fflush(stdout);  // keep our lines before the script's
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) {
    return 127;
  }
  int status = 0;
  if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status)) {
    return 1;
  }
  return WEXITSTATUS(status);
}

}  // namespace ddmr::app

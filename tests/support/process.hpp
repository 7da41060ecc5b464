#pragma once
// Runs a shell command for end-to-end tests and captures its exit code and combined output; or
// starts one in the background, to be signalled (fault tests) and waited for.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <string>

namespace stillslam::test {

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

inline CommandResult run_command(const std::string& command) {
  CommandResult result;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) {
    return result;
  }
  std::array<char, 4096> buffer{};
  while (fgets(buffer.data(), static_cast<int>(buffer.size()), pipe) != nullptr) {
    result.output += buffer.data();
  }
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

// Starts `command` under /bin/sh with its output going to `log` (a file path); the shell execs
// the command, so signals sent to the returned pid reach the command itself. -1 on failure.
inline pid_t start_command(const std::string& command, const std::string& log) {
  const std::string line = "exec " + command + " > '" + log + "' 2>&1";
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", line.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

struct ProcessEnd {
  int exit_code = -1;  // when it exited
  int signal = 0;      // when a signal ended it
};

inline ProcessEnd wait_for(pid_t pid) {
  int status = 0;
  ProcessEnd end;
  if (waitpid(pid, &status, 0) != pid) {
    return end;
  }
  if (WIFEXITED(status)) {
    end.exit_code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    end.signal = WTERMSIG(status);
  }
  return end;
}

inline std::string quoted(const std::string& text) {
  return "'" + text + "'";
}

}  // namespace stillslam::test

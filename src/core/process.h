#pragma once
// Child processes through posix_spawn: an argv, never a shell, so a path with spaces or quotes
// reaches the child as it is.

#include <string>
#include <sys/types.h>
#include <vector>

namespace j4d {

struct SpawnOptions {
    bool nullInput = false;       // stdin from /dev/null
    bool nullOutput = false;      // stdout to /dev/null
    bool nullErrors = false;      // stderr to /dev/null
    int errorsFd = -1;            // >= 0: stderr to this descriptor instead (a pipe the parent reads)
    bool closeOthers = false;     // close descriptors 3 and up in the child (a server's sockets)
    bool defaultSigpipe = false;  // SIGPIPE back to its default action (a server ignores it)
};

/// Starts argv[0] (looked up in PATH when it holds no '/'). Throws RuntimeError naming the
/// command when it cannot be started.
pid_t spawnProcess(const std::vector<std::string>& argv, const SpawnOptions& options = {});

/// Waits for the child to end (retrying EINTR): its exit status, or 128 + the signal that ended it.
int waitProcess(pid_t pid);

/// spawnProcess, then waitProcess.
int runProcess(const std::vector<std::string>& argv, const SpawnOptions& options = {});

/// The argv as one line for messages, words joined by spaces (not for a shell).
std::string commandLine(const std::vector<std::string>& argv);

}  // namespace j4d

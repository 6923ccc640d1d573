#include "core/process.h"

#include <cerrno>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include "core/error.h"

extern char** environ;

namespace j4d {

std::string commandLine(const std::vector<std::string>& argv) {
    std::string line;
    for (const auto& a : argv) line += (line.empty() ? "" : " ") + a;
    return line;
}

pid_t spawnProcess(const std::vector<std::string>& args, const SpawnOptions& o) {
    if (args.empty()) throw RuntimeError("cannot start a process without a command");
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    posix_spawn_file_actions_t io;
    posix_spawn_file_actions_init(&io);
    if (o.nullInput) posix_spawn_file_actions_addopen(&io, 0, "/dev/null", O_RDONLY, 0);
    if (o.nullOutput) posix_spawn_file_actions_addopen(&io, 1, "/dev/null", O_WRONLY, 0);
    if (o.errorsFd >= 0)
        posix_spawn_file_actions_adddup2(&io, o.errorsFd, 2);
    else if (o.nullErrors)
        posix_spawn_file_actions_addopen(&io, 2, "/dev/null", O_WRONLY, 0);
    if (o.closeOthers) posix_spawn_file_actions_addclosefrom_np(&io, 3);
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    if (o.defaultSigpipe) {
        // Ignored signals survive exec; the child gets SIGPIPE's default back.
        sigset_t defaults;
        sigemptyset(&defaults);
        sigaddset(&defaults, SIGPIPE);
        posix_spawnattr_setsigdefault(&attr, &defaults);
        posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF);
    }
    pid_t pid = -1;
    const int err = ::posix_spawnp(&pid, argv[0], &io, &attr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&io);
    posix_spawnattr_destroy(&attr);
    if (err != 0) throw RuntimeError("cannot start " + commandLine(args) + ": " + std::strerror(err));
    return pid;
}

int waitProcess(pid_t pid) {
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) throw RuntimeError(std::string("waitpid failed: ") + std::strerror(errno));
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

int runProcess(const std::vector<std::string>& argv, const SpawnOptions& options) {
    return waitProcess(spawnProcess(argv, options));
}

}  // namespace j4d

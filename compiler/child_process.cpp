#include "child_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <thread>

#include "interruption.hpp"

extern char** environ;

namespace ambc::child_process {

namespace fs = std::filesystem;

namespace {

// The environment of a child: ambc's, with every temporary directory a
// library might use pointed at `dir`. GetDP is linked with Open MPI, whose
// start-up makes a session directory <TMPDIR>/ompi.<host>.<uid>/jf.<n> and
// leaves it behind on every run: inside `dir` it goes with ambc's folder.
std::vector<std::string> child_environment(const fs::path& dir) {
    const std::vector<std::string> overridden = {"TMPDIR", "TMP", "TEMP", "OMPI_MCA_orte_tmpdir_base"};
    std::vector<std::string> env;
    for (char** e = environ; *e != nullptr; ++e) {
        const std::string entry(*e);
        const std::string name = entry.substr(0, entry.find('='));
        if (std::find(overridden.begin(), overridden.end(), name) == overridden.end()) env.push_back(entry);
    }
    for (const auto& name : overridden) env.push_back(name + "=" + dir.string());
    return env;
}

// Blocks until `pid` has exited, without reaping it (it stays a zombie, so
// neither its pid nor its process group id can be reused meanwhile).
void wait_exited(pid_t pid) {
    siginfo_t info{};
    while (::waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOWAIT) != 0 && errno == EINTR) {
    }
}

// True once `pid` has exited (not reaped).
bool has_exited(pid_t pid) {
    siginfo_t info{};
    info.si_pid = 0;
    while (::waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOWAIT | WNOHANG) != 0)
        if (errno != EINTR) return true;  // ECHILD: gone already
    return info.si_pid == pid;
}

}  // namespace

std::string tail_of(const fs::path& file, std::size_t lines) {
    std::ifstream in(file);
    std::vector<std::string> all;
    for (std::string line; std::getline(in, line);) all.push_back(line);
    std::string out;
    for (std::size_t k = all.size() > lines ? all.size() - lines : 0; k < all.size(); ++k) out += "\n  " + all[k];
    return out;
}

std::string status_text(int status) {
    return WIFEXITED(status)     ? fmt::format("exit status {}", WEXITSTATUS(status))
           : WIFSIGNALED(status) ? fmt::format("signal {}", WTERMSIG(status))
                                 : std::string("an unknown status");
}

bool succeeded(int status) { return WIFEXITED(status) && WEXITSTATUS(status) == 0; }

int run_tool(const ToolRun& run) {
    const auto& argv = run.argv;
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addchdir_np(&actions, run.dir.c_str());
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, run.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    // Its own process group, so that it and whatever it starts end together;
    // no signal blocked or ignored (ambc blocks the ones it waits for).
    posix_spawnattr_t attributes;
    posix_spawnattr_init(&attributes);
    posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
    posix_spawnattr_setpgroup(&attributes, 0);
    sigset_t none, defaults;
    sigemptyset(&none);
    posix_spawnattr_setsigmask(&attributes, &none);
    sigemptyset(&defaults);
    for (int s : {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGPIPE}) sigaddset(&defaults, s);
    posix_spawnattr_setsigdefault(&attributes, &defaults);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    const std::vector<std::string> env_text = child_environment(run.dir);
    std::vector<char*> env;
    for (const auto& e : env_text) env.push_back(const_cast<char*>(e.c_str()));
    env.push_back(nullptr);
    pid_t pid = 0;
    std::unique_ptr<interruption::Cleanup> on_signal;
    int spawned = 0;
    {
        // Spawned and registered as one step: an interruption sees either
        // no child or one it will end.
        auto lock = interruption::hold();
        spawned = posix_spawnp(&pid, argv[0].c_str(), &actions, &attributes, args.data(), env.data());
        if (spawned == 0)
            on_signal = std::make_unique<interruption::Cleanup>([pid] {
                ::kill(-pid, SIGKILL);
                wait_exited(pid);
            });
    }
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attributes);
    if (spawned == ENOENT)
        throw std::runtime_error(fmt::format("{} is not installed (not found on PATH){}", argv[0], run.missing_hint));
    if (spawned != 0) throw std::runtime_error(fmt::format("cannot run {}: {}", argv[0], std::strerror(spawned)));
    // Polled, from every millisecond up to every 50.
    const auto started = std::chrono::steady_clock::now();
    bool timed_out = false;
    for (auto pause = std::chrono::milliseconds(1); !has_exited(pid);
         pause = std::min(pause * 2, std::chrono::milliseconds(50))) {
        if (std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count() > run.time_limit) {
            ::kill(-pid, SIGKILL);
            wait_exited(pid);
            timed_out = true;
            break;
        }
        std::this_thread::sleep_for(pause);
    }
    // The group's leader has exited: whatever it left in its group goes too,
    // then the child is dropped from the cleanups before it is reaped (after
    // which its pid may name another process).
    ::kill(-pid, SIGKILL);
    on_signal.reset();
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) throw std::runtime_error(fmt::format("waiting for {}: {}", argv[0], std::strerror(errno)));
    if (timed_out)
        throw std::runtime_error(fmt::format("{} ran longer than its time limit of {:g} s while {} and was stopped{}",
                                             argv[0], run.time_limit, run.what, run.time_limit_hint));
    return status;
}

}  // namespace ambc::child_process

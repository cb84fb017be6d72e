// What an interrupted ambc leaves behind: nothing. SIGINT, SIGTERM and SIGHUP
// (Ctrl-C, `kill`, a closed terminal) run the cleanups registered at that
// moment (a staging folder's files, the FE check's temporary folder and its
// gmsh/GetDP process groups) and then end the process by that signal, as if
// ambc had not caught it (the shell still sees "killed by SIGINT").
//
// Why a thread and not a signal handler: a cleanup removes files by name and
// waits for child processes, which std::filesystem and a mutex cannot do in a
// handler (neither is async-signal-safe). install() blocks the three signals
// in the calling thread before any other thread exists, so every thread
// inherits the mask and only one thread, the one install() starts, ever
// receives them, in sigwait(), as an ordinary function call. Work that
// changes what a cleanup undoes (creating a file in a staging folder,
// starting a child) holds the registry's lock, so a cleanup never runs
// half-way through a step and always sees a consistent list.
//
// A child process must not inherit the blocked mask (it would ignore
// SIGTERM): solver_process.cpp spawns with the mask cleared.
// SIGKILL cannot be caught; what it leaves, the next run removes where it can
// prove the leftovers are ambc's (emit/io/output_writer.hpp).
#pragma once

#include <functional>
#include <mutex>

namespace ambc::interruption {

// Once, first thing in main, before any thread starts. Without it (library
// callers, tests) signals keep their default action and the registry below
// is only bookkeeping.
void install();

// A cleanup registered for as long as this lives; the latest registered runs first.
class Cleanup {
public:
    explicit Cleanup(std::function<void()> action);
    ~Cleanup();
    Cleanup(const Cleanup&) = delete;
    Cleanup& operator=(const Cleanup&) = delete;

private:
    unsigned long id_;
};

// Held across a step that changes what a registered cleanup would undo: an
// interruption waits for the step to end. Recursive, so a step may register
// or drop a Cleanup while holding it.
std::unique_lock<std::recursive_mutex> hold();

// Test hooks, read by tests/cli_check.cmake, tests/output_safety_check.cmake
// and tests/html_check.cmake only. AMBC_TEST_CRASH_AT=<point> kills the
// process (SIGKILL) at that point, so a test can show what a kill there
// leaves behind; AMBC_TEST_SIGNAL_AT=<point> sends the process SIGINT there,
// as a Ctrl-C at that moment would, and waits for it to end. Points of
// emit/io/output_writer.cpp: "staging" (one file of the first set staged),
// "staged" (every set staged, none published), "published" (the first set
// published, its old folder not yet removed); of emit/report/gnuplot.cpp:
// "plotting" (a figure's files written, gnuplot not yet run).
void test_point(const char* point);

}  // namespace ambc::interruption

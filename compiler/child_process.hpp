// The tools ambc starts (gmsh, GetDP, gnuplot) as child processes, one way:
// argv run directly (no shell between, so nothing in a file name or a spec
// can become a command), in a folder of ambc's, in a process group of its
// own that ends as a whole on a signal to ambc (interruption.hpp) or at a
// time limit, and with every temporary directory a library might use
// pointing into that folder, so that nothing of it outlives the folder.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace ambc::child_process {

struct ToolRun {
    std::vector<std::string> argv;  // argv[0] looked up on PATH
    std::filesystem::path dir;      // its working directory and TMPDIR
    std::filesystem::path log;      // its stdout and stderr
    std::string what;               // what it is doing, for messages ("meshing operating point 'nominal, bias'")
    double time_limit = 600;        // seconds, then it is killed
    std::string missing_hint;       // said after "<tool> is not installed (not found on PATH)"
    std::string time_limit_hint;    // said after "... ran longer than its time limit"
};

// Runs it to the end and returns its wait status (waitpid's). Throws
// std::runtime_error when it is not installed or ran past its time limit.
int run_tool(const ToolRun& run);

// "exit status 1", "signal 9": a wait status for messages.
std::string status_text(int status);
bool succeeded(int status);

// The last `lines` lines of a log, each on a line of its own, indented.
std::string tail_of(const std::filesystem::path& file, std::size_t lines);

}  // namespace ambc::child_process

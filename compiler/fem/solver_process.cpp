#include "fem/solver_process.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "child_process.hpp"

namespace ambc::fem {

namespace fs = std::filesystem;

namespace {

std::string read_text(const fs::path& file, const std::string& at) {
    std::ifstream in(file);
    if (!in) throw std::runtime_error("GetDP wrote no " + file.filename().string() + " at " + at);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// GetDP's Table format: each line is its coordinates and header numbers,
// then the value's components; `components` of them are at the end.
std::vector<std::vector<double>> table_rows(const std::string& text, std::size_t components) {
    std::vector<std::vector<double>> rows;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) {
        std::istringstream fields(line);
        std::vector<double> numbers;
        for (double v; fields >> v;) numbers.push_back(v);
        if (numbers.empty()) continue;
        if (numbers.size() < components) throw std::runtime_error("GetDP output line with too few numbers: " + line);
        rows.emplace_back(numbers.end() - static_cast<std::ptrdiff_t>(components), numbers.end());
    }
    return rows;
}

// $Nodes / $Elements counts of a version 2.2 mesh; triangles are type 2.
void count_mesh(const fs::path& msh, std::size_t& nodes, std::size_t& triangles) {
    std::ifstream in(msh);
    std::string line;
    nodes = triangles = 0;
    while (std::getline(in, line)) {
        if (line == "$Nodes") {
            in >> nodes;
        } else if (line == "$Elements") {
            std::size_t count = 0;
            in >> count;
            std::getline(in, line);
            for (std::size_t k = 0; k < count && std::getline(in, line); ++k) {
                std::istringstream fields(line);
                std::size_t number = 0, type = 0;
                fields >> number >> type;
                if (type == 2) ++triangles;
            }
        }
    }
}

}  // namespace


void run_tool(const std::vector<std::string>& argv, const fs::path& dir, const std::string& log, const std::string& what,
              double time_limit) {
    const fs::path log_path = dir / (log + ".log");
    const int status = child_process::run_tool(
        {argv, dir, log_path, what, time_limit,
         "; `ambc fem` needs gmsh and getdp (Debian packages gmsh and getdp, scripts/install-deps.sh)",
         " (`ambc fem --time-limit` sets the limit; a coarser --mesh takes less time)"});
    const bool ok = child_process::succeeded(status);
    // gmsh exits 0 after some errors (an Error() in the .geo prints and goes on): its log says so.
    bool logged_error = false;
    {
        std::ifstream in(log_path);
        for (std::string line; std::getline(in, line);)
            if (line.rfind("Error", 0) == 0 || line.find("] Error") != std::string::npos) logged_error = true;
    }
    if (!ok || logged_error)
        // (not the folder: it is a temporary, gone by the time this is read)
        throw std::runtime_error(fmt::format("{} failed ({}{}) while {}; the end of its output:{}", argv[0],
                                             child_process::status_text(status), ok ? ", with errors in its log" : "",
                                             what, child_process::tail_of(log_path, 12)));
}

Solution solve_point(const CrossSection& section, const OperatingPoint& point, const MeshOptions& mesh,
                     double relative_permeability, const fs::path& dir, double time_limit) {
    const auto start = std::chrono::steady_clock::now();
    fs::create_directories(dir);
    std::ofstream(dir / "model.geo") << geo_file(section, point, mesh);
    std::ofstream(dir / "model.pro") << pro_file(section, point, relative_permeability);
    // GetDP 3.2 reads meshes of format 2.2, not gmsh 4.8's default 4.1.
    const std::string at = fmt::format("operating point '{}'", point.label);
    run_tool({"gmsh", "-2", "-format", "msh22", "-v", "4", "model.geo", "-o", "model.msh"}, dir, "gmsh", "meshing " + at,
             time_limit);
    run_tool({"getdp", "model.pro", "-msh", "model.msh", "-solve", "Magnetostatics", "-pos", "Results", "-v", "3"}, dir,
             "getdp", "solving " + at, time_limit);
    Solution s;
    const auto globals = table_rows(read_text(dir / "force.txt", at), 1);
    if (globals.size() != 3) throw std::runtime_error("GetDP's force.txt at " + at + " has not 3 lines");
    s.force_x = globals[0][0];
    s.force_y = globals[1][0];
    s.energy = globals[2][0];
    // az at the + edge, az at the - edge, then B (3 components), per pole.
    const std::string text = read_text(dir / "poles.txt", at);
    std::istringstream in(text);
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);)
        if (line.find_first_not_of(" \t\r") != std::string::npos) lines.push_back(line);
    const std::size_t n = section.pole_angles.size();
    if (lines.size() != 3 * n) throw std::runtime_error("GetDP's poles.txt at " + at + " has not 3 lines per pole");
    for (std::size_t k = 0; k < n; ++k) {
        const double plus = table_rows(lines[3 * k], 1)[0][0];
        const double minus = table_rows(lines[3 * k + 1], 1)[0][0];
        const auto b = table_rows(lines[3 * k + 2], 3)[0];
        const PoleProbe probe = pole_probe(section, k);
        PoleField f;
        f.flux_per_metre = plus - minus;
        f.mean_flux_density = f.flux_per_metre / section.pole_width;
        f.centre_flux_density = b[0] * probe.ux + b[1] * probe.uy;
        s.poles.push_back(f);
    }
    count_mesh(dir / "model.msh", s.nodes, s.triangles);
    s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return s;
}

std::vector<Solution> solve_points(const CrossSection& section, const std::vector<OperatingPoint>& points,
                                   const MeshOptions& mesh, double relative_permeability, const fs::path& dir,
                                   unsigned parallel, Progress* progress, double time_limit) {
    std::vector<Solution> solutions(points.size());
    std::vector<std::exception_ptr> failures(points.size());
    std::atomic<std::size_t> next{0}, done{0};
    std::mutex progress_mutex;
    const auto work = [&] {
        for (std::size_t k; (k = next++) < points.size();) {
            try {
                solutions[k] = solve_point(section, points[k], mesh, relative_permeability, dir / fmt::format("point{}", k + 1),
                                           time_limit);
            } catch (...) {
                failures[k] = std::current_exception();
                next = points.size();  // no new work after a failure
            }
            const std::size_t finished = ++done;
            std::lock_guard<std::mutex> lock(progress_mutex);
            if (progress) progress->advance(finished, points.size());
        }
    };
    std::vector<std::thread> workers;
    for (unsigned t = 1; t < std::max(1u, parallel); ++t) workers.emplace_back(work);
    work();
    for (auto& w : workers) w.join();
    for (const auto& f : failures)
        if (f) std::rethrow_exception(f);
    return solutions;
}

TemporaryFolder::TemporaryFolder() {
    std::string pattern = (fs::temp_directory_path() / "ambc-fem-XXXXXX").string();
    // Made and registered as one step. Cleanups run latest first, and the
    // children's are registered after this one: they end before their folder goes.
    auto lock = interruption::hold();
    if (::mkdtemp(pattern.data()) == nullptr)
        throw std::runtime_error(fmt::format("cannot create a temporary folder {}: {}", pattern, std::strerror(errno)));
    path_ = pattern;
    on_signal_ = std::make_unique<interruption::Cleanup>([path = path_] {
        std::error_code ignored;
        fs::remove_all(path, ignored);
    });
}

TemporaryFolder::~TemporaryFolder() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
    on_signal_.reset();
}

}  // namespace ambc::fem

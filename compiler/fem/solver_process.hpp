// gmsh and GetDP as child processes: one operating point meshed and solved in
// a folder of its own, and a batch of points two at a time.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "fem/cross_section.hpp"
#include "interruption.hpp"
#include "progress.hpp"

namespace ambc::fem {

// Runs argv[0] (looked up on PATH) with argv in `dir`, no shell in between,
// in a process group of its own (ended as a whole on a signal to ambc or at
// the time limit: interruption.hpp) and with TMPDIR (and Open MPI's session
// directory, which GetDP's MPI start-up makes there) pointing into `dir`, so
// that nothing of it outlives ambc's temporary folder. Its stdout and stderr
// go to dir/<log>.log. `what` says what it was doing, for messages ("meshing
// operating point 'nominal, bias'"). Throws std::runtime_error naming the
// tool, its exit status and the tail of its output when it fails, when it
// runs longer than `time_limit` seconds (killed), and saying so when it is
// not installed.
void run_tool(const std::vector<std::string>& argv, const std::filesystem::path& dir, const std::string& log,
              const std::string& what, double time_limit);

struct PoleField {
    double flux_per_metre = 0;  // Wb/m through the face at mid-gap, out of the rotor
    double mean_flux_density = 0;  // that over the pole width [T]
    double centre_flux_density = 0;  // outward B at the face's centre, mid-gap [T]
};

struct Solution {
    double force_x = 0, force_y = 0;  // on the rotor [N], Maxwell stress (Arkkio's band)
    double energy = 0;                // magnetic energy of the whole model [J]
    std::vector<PoleField> poles;
    std::size_t nodes = 0, triangles = 0;
    double seconds = 0;  // wall time of mesh + solve
};

// Seconds one gmsh or GetDP run may take by default: 10 minutes, some 30
// times a loaded machine's mesh and solve at the finest --mesh the FE check
// is used with; a bound, so that no geometry runs gmsh without end.
inline constexpr double default_tool_time_limit = 600;

Solution solve_point(const CrossSection& section, const OperatingPoint& point, const MeshOptions& mesh,
                     double relative_permeability, const std::filesystem::path& dir,
                     double time_limit = default_tool_time_limit);

// Every point, `parallel` at a time, each in dir/point<k>/; `progress` (may be
// null) hears how many are done.
std::vector<Solution> solve_points(const CrossSection& section, const std::vector<OperatingPoint>& points,
                                   const MeshOptions& mesh, double relative_permeability,
                                   const std::filesystem::path& dir, unsigned parallel, Progress* progress,
                                   double time_limit = default_tool_time_limit);

// A fresh folder under the system's temporary directory, removed when this
// dies or ambc is interrupted (SIGINT, SIGTERM, SIGHUP).
class TemporaryFolder {
public:
    TemporaryFolder();
    ~TemporaryFolder();
    TemporaryFolder(const TemporaryFolder&) = delete;
    TemporaryFolder& operator=(const TemporaryFolder&) = delete;
    [[nodiscard]] const std::filesystem::path& path() const { return path_; }

private:
    std::filesystem::path path_;
    std::unique_ptr<interruption::Cleanup> on_signal_;
};

}  // namespace ambc::fem

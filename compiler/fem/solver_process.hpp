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

// Runs gmsh or GetDP (argv[0]) in `dir` as child_process.hpp runs a tool,
// its stdout and stderr in dir/<log>.log. `what` says what it was doing, for
// messages ("meshing operating point 'nominal, bias'"). Throws
// std::runtime_error naming the tool, its exit status and the tail of its
// output when it fails (gmsh also when its log has an Error line, after which
// it may exit 0), when it runs longer than `time_limit` seconds (killed), and
// saying so when it is not installed.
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

// `ambc fem SPEC`: the circuit model checked against a 2-D finite-element
// solution of the spec's geometry (ir/geometry.hpp) at operating points round
// the nominal position.
//
// Operating points: the rotor at nominal and displaced by +-displacement*g0
// along each in-plane translation dof, each with the bias currents Î0 alone
// and with Î0 +- a control current along each dof's force. Î0 is the bias
// linearization's (its base case, c0 times W's bias column) when the compile
// solved one; else alternating +-1 A on the poles in stator order, projected
// on the independent currents. The control current for dof j is the
// least-norm ΔÎ with ∂F/∂Î ΔÎ along e_j (∂F_j/∂Î = 2 X_j Î0, eq 16), scaled
// to control*|Î0|.
#pragma once

#include <nlohmann/json.hpp>

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "emit/gnuplot.hpp"
#include "fem/cross_section.hpp"
#include "fem/solver_process.hpp"
#include "pipeline.hpp"

namespace ambc::fem {

struct FemOptions {
    double mesh = 0.25;          // element size in the gap / g0
    double displacement = 0.1;   // rotor displacement / g0
    double control = 0.25;       // |ΔÎ| / |Î0|
    bool small = false;          // three points only (nominal bias, control along the first dof, displaced)
    bool convergence = true;     // solve one point again at half the mesh size
    unsigned parallel = 2;       // solver processes at once
    // Overrides the iron's relative permeability (tests: near-ideal iron).
    std::optional<double> relative_permeability;
};

// The iron's relative permeability in the FE model and where it comes from.
struct IronPermeability {
    double relative = 0;
    std::string source;  // "iron.permeability" or the default's reason
};
IronPermeability iron_permeability(const ir::Actuator& actuator);

struct PointResult {
    OperatingPoint point;
    std::vector<double> currents;  // Î, the independent currents [A]
    std::vector<double> position;  // every dof's value
    std::vector<double> circuit_force, fe_force;  // generalized force per in-plane dof [N]
    std::vector<double> circuit_flux_density;     // per pole [T] (eq 9)
    Solution fe;
};

struct Derivative {
    std::string dof;
    double circuit = 0, fe = 0;  // same stencil for both
    double circuit_exact = 0;    // from the model's X_j or dX (eq 16)
};

struct FemCheck {
    std::string spec, name;
    CrossSection section;
    IronPermeability iron;
    FemOptions options;
    std::vector<std::string> plane_dofs;  // dofs that translate the rotor in the plane of the poles
    std::vector<std::array<double, 2>> dof_directions;  // rotor displacement per unit of each
    std::string bias_source;
    std::vector<PointResult> points;
    std::vector<Derivative> current_gain, position_stiffness;  // K_i [N/A along ΔÎ], K_x [N/m]
    // Co-energy check: the Maxwell-stress force at nominal against ∂W/∂q at
    // constant current from the displaced solutions (linear iron: W = W').
    std::vector<Derivative> energy_force;
    std::string convergence_point;
    double convergence_change = 0;  // relative change of |F_FE| at half the mesh size
    double convergence_b_change = 0;  // of the first pole's mean gap B
    std::size_t convergence_nodes = 0;
    double seconds = 0, seconds_per_solve = 0;
};

// Throws SpecError for a spec without geometry or whose dofs do not translate
// the rotor; std::runtime_error when gmsh or GetDP fail.
FemCheck run_fem_check(const Compilation& compilation, const FemOptions& options, Progress* progress = nullptr);

nlohmann::ordered_json fem_json(const FemCheck& check);
std::string fem_table(const FemCheck& check);
emit::Plot fem_plot(const FemCheck& check);

}  // namespace ambc::fem

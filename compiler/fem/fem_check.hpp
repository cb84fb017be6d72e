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

#include "emit/report/gnuplot.hpp"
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
    bool fit = true;             // fit fringing (and iron, for an ideal-iron spec) to the FE forces
    unsigned parallel = 2;       // solver processes at once
    double time_limit = default_tool_time_limit;  // seconds one gmsh or GetDP run may take (solver_process.hpp)
    // Overrides the iron's relative permeability (tests: near-ideal iron).
    std::optional<double> relative_permeability;
};

// The iron's relative permeability in the FE model and where it comes from.
struct IronPermeability {
    double relative = 0;
    std::string source;  // "iron.permeability" or the default's reason
};
// Without iron.permeability the circuit is ideal; the FE model needs a finite
// value, high enough that the iron costs under 1 % of the gap mmf here.
inline constexpr double default_relative_permeability = 10000.0;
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

// The circuit terms (ir::Fringing, and ir::Iron's permeability and path when
// the spec gives none) that make the circuit model match the FE forces best:
// least squares over every point's force, a golden-section search over the
// fringing factor k, re-deriving the model for each k; then the slot leakage
// from the energies.
struct CircuitFit {
    bool iron_added = false;     // the spec has ideal iron: the FE's mu_r and a path from the geometry are added
    double path_length = 0;      // [m] at the pole's area, when iron_added
    double factor = 0;           // fringing k
    double reach = 0;            // [m] the fringe's reach: half the narrowest slot opening at the bore
    bool at_bound = false;       // the best k is the search interval's end: the form cannot do better
    double rms_iron_only = 0;    // with the iron added and k = 0 (equal to rms_before without iron_added)
    double rms_before = 0, rms_after = 0;    // sqrt(sum (F_circ - F_FE)^2 / sum F_FE^2) over the points
    double worst_before = 0, worst_after = 0;  // largest | |F_circ|/|F_FE| - 1 | of the loaded points
    std::vector<Derivative> current_gain, position_stiffness;  // with the fitted model
    // Slot leakage (ir::Leakage) from the FE energies the fitted circuit
    // leaves over, by least squares (0 when none is left).
    double leakage = 0;                                 // P_L [H]
    double energy_rms_before = 0, energy_rms_after = 0;  // of the energy, relative, without and with P_L
    double leakage_share = 0;                           // largest share of a point's FE energy in the leakage
    std::string snippet;         // YAML to paste into the spec
    std::size_t models_derived = 0;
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
    std::optional<CircuitFit> fit;
    double seconds = 0, seconds_per_solve = 0;
};

// Throws SpecError for a spec without geometry or whose dofs do not translate
// the rotor; std::runtime_error when gmsh or GetDP fail.
FemCheck run_fem_check(const Compilation& compilation, const FemOptions& options, Progress* progress = nullptr);

nlohmann::ordered_json fem_json(const FemCheck& check);
std::string fem_table(const FemCheck& check);
emit::Plot fem_plot(const FemCheck& check);

}  // namespace ambc::fem

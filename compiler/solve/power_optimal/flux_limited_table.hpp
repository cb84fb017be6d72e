// The flux-limited inverse as a look-up table: the power-optimal currents with
// every pole and iron segment held within B_sat (trace_flux_limited), from
// f = 0 out to the capacity C(θ) of each direction, so that the emitted
// inverse delivers the bearing's whole load capacity.
//
// Why this layout, and not the power-optimal table's:
//  - Magnitude. The constrained map ends in a fold at C(θ): the currents go
//    like √(C − |f|) there, which no polynomial in |f| follows. Nodes are
//    uniform in t with |f| = C(θ)·ρ(t), ρ(t) = 1 − (1 − t)², so that
//    C − |f| = C·(1 − t)² and the square root becomes linear in t. (A ρ
//    that also turned the √|f| growth from a small bias near f = 0 linear,
//    2t² then 1 − 2(1 − t)², was tried: it thins the nodes where rows start
//    to be held, and the 8-pole's error doubled.)
//  - Angle. C(θ) has corners where the set of rows held at B_sat at the
//    capacity changes (for the 8-pole, on the bisectors between poles). Angle
//    nodes are put on every corner, and each segment between two corners is
//    interpolated on its own (one-sided stencils at its ends), so that no
//    interpolant spans a corner.
//  - Values only. The derivative along the ray is singular at the fold and
//    the angle derivative at fixed t involves C'(θ), which is one-sided at
//    corners; cubic Lagrange interpolation over 4 × 4 nodes needs neither.
// The active-set changes inside a ray (the first row reaching B_sat) are
// kinks no layout follows exactly; the dense check bounds their error.
#pragma once

#include <Eigen/Dense>

#include <cstdint>
#include <string>
#include <vector>

#include "ambc/interpolation.hpp"
#include "solve/power_optimal/power_optimal.hpp"

namespace ambc::solve {

struct FluxLimitedSegment {
    double start = 0;     // diamond angle of its first node (a corner of C(θ), or a split)
    double end = 0;       // diamond angle of the next segment's first node (may exceed 4: wraps)
    int cells = 0;        // ≥ 3: a cubic stencil fits inside
    int first_node = 0;   // index of its first angle node; its last node is the next segment's first
    bool corner = false;  // start is a corner of C(θ) (else a split of a corner-free stator)
};

// Two dofs: angle nodes around the circle, in segments (below). One dof:
// two "angle" nodes, 0 for f > 0 and 1 for f < 0, and no segments.
// Node (a, m) is the point at |f| = capacity[a]·ρ(m/(M − 1)) towards node a.
struct FluxLimitedTable {
    Eigen::Index set_count = 0;
    Eigen::Index dof_count = 0;
    int magnitudes = 0;                   // M: t_m = m/(M − 1)
    std::vector<FluxLimitedSegment> segments;
    std::vector<double> node_diamond;     // D of every angle node, ascending from segments[0].start
    std::vector<double> corner_angles;    // θ of the corners of C(θ) [rad, 0..2π)
    std::vector<double> capacity;         // C at every angle node [N]
    std::vector<double> inverse_capacity; // 1/C at every angle node [1/N]: what the look-up interpolates
    std::vector<double> values;           // (node·M + m)·sets + c: set currents [A]
    double min_capacity = 0, max_capacity = 0;
    double max_residual = 0;              // worst relative residual of the constrained conditions at the nodes
    double node_flux_ratio = 0;           // max |B|/B_sat at the nodes
    double max_force_error = 0;           // worst |F(i(f)) − f| / max_capacity between the nodes
    double sample_flux_ratio = 0;         // max |B|/B_sat of the interpolated currents at those samples
    int interpolation_samples = 0;
    std::vector<std::string> corner_active;  // rows held at B_sat at each corner's capacity
    // The segments as the look-up reads them (ambc::CapacitySegments, which
    // the emitter writes out and interpolate_flux_limited passes to the
    // runtime): start, cells per unit of D, first node, cells, and the
    // segment of each of `segment_bucket_count` buckets.
    struct SegmentIndex {
        std::vector<double> start, cells_per_unit;
        std::vector<std::size_t> first_node, cells;
        std::vector<std::uint16_t> bucket;
    } segment_index;
};

// The runtime's bucket count (ambc::CapacitySegments' default).
inline constexpr std::size_t segment_bucket_count = ambc::default_segment_buckets;

// Fills table.segment_index from table.segments.
void index_segments(FluxLimitedTable& table);

// |f| = C·ρ(t) and back.
inline double flux_limited_rho(double t) { return 1 - (1 - t) * (1 - t); }

// Traces the constrained map, places the corners, fills the table and checks
// it densely. `cells_hint` cells around the circle (at least 3 per segment),
// `magnitudes` nodes per ray (≥ 4); `force_bound` is a force no direction
// can exceed (the continuation's step scale). Throws PowerOptimalError when a ray does
// not land on its nodes or the interpolant misses by more than
// table_force_tolerance of the largest capacity. One or two dofs.
FluxLimitedTable build_flux_limited_table(const PowerOptimalProblem& problem, const FluxMap& flux, int cells_hint,
                                          int magnitudes, double force_bound);

// The table's interpolant as the emitted header evaluates it (double): set
// currents for `force`, its magnitude clamped to the capacity of its
// direction (at_capacity tells). The capacity of that direction on request.
Eigen::VectorXd interpolate_flux_limited(const FluxLimitedTable& table, const Eigen::VectorXd& force,
                                         bool* at_capacity = nullptr, double* capacity = nullptr);

}  // namespace ambc::solve

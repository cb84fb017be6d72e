#include "solve/power_optimal/power_optimal_table.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "solve/parallel.hpp"
#include "solve/power_optimal/kkt.hpp"

namespace ambc::solve {

using Eigen::MatrixXd;
using Eigen::VectorXd;

double angle_of_diamond(double diamond, double* dtheta_ddiamond) {
    const double q = std::floor(diamond);
    const double d = diamond - q;
    if (dtheta_ddiamond) *dtheta_ddiamond = 1.0 / (d * d + (1 - d) * (1 - d));
    return q * std::numbers::pi / 2 + std::atan2(d, 1 - d);
}

PowerOptimalTable build_table(const PowerOptimalProblem& p, double force_max, int angles, int magnitudes) {
    const Eigen::Index s = p.set_count(), k = p.dof_count();
    PowerOptimalTable table;
    table.set_count = s;
    table.dof_count = k;
    table.force_max = force_max;
    table.magnitudes = magnitudes;
    const double h = force_max / (magnitudes - 1);
    std::vector<double> nodes(static_cast<std::size_t>(magnitudes));
    for (int m = 0; m < magnitudes; ++m) nodes[static_cast<std::size_t>(m)] = m * h;
    const auto fold_error = [&](const Fold& fold) {
        return PowerOptimalError(fmt::format(
            "the KKT matrix of eq 15 turns singular (a fold of the power-optimal map) at force magnitude {:.6g} in "
            "direction {}: no table is emitted past it; lower force_max below {:.6g}",
            fold.magnitude, direction_text(p, fold.direction, 6), fold.magnitude));
    };
    const auto allocate = [&] { table.values.assign(table.node_count() * table.vectors_per_node() * static_cast<std::size_t>(s), 0.0); };

    if (k == 1) {
        VectorXd plus(1), minus(1);
        plus << 1.0;
        minus << -1.0;
        const RayNodes up = trace_ray(p, plus, nodes), down = trace_ray(p, minus, nodes);
        if (down.fold) throw fold_error(*down.fold);
        if (up.fold) throw fold_error(*up.fold);
        allocate();
        for (int m = 0; m < 2 * magnitudes - 1; ++m) {
            const OptimalPoint& at = m < magnitudes - 1 ? down.nodes[static_cast<std::size_t>(magnitudes - 1 - m)]
                                                        : up.nodes[static_cast<std::size_t>(m - (magnitudes - 1))];
            table.max_residual = std::max(table.max_residual, at.residual);
            const auto node = static_cast<std::size_t>(m);
            table.vector(node, 0) = at.currents;
            table.vector(node, 1) = h * sensitivity(p, at, plus).head(s);
        }
        return table;
    }
    if (k != 2) throw PowerOptimalError("power-optimal tables are laid out for one or two force dofs; this actuator has " + std::to_string(k));

    if (angles % 4 != 0) throw PowerOptimalError("a two-dof table needs a number of angles divisible by 4 (one cell never spans two quadrants)");
    table.angles = angles;
    allocate();
    const double ddiamond = 4.0 / angles;
    // Rays are independent and write their own nodes: two threads, and the
    // fold of the lowest angle reported, as a sequential loop would.
    std::vector<double> ray_residual(static_cast<std::size_t>(angles), 0.0);
    in_parallel(static_cast<std::size_t>(angles), solver_threads(), [&](std::size_t ray_index) {
        const int a = static_cast<int>(ray_index);
        double dtheta_ddiamond = 0;
        const double theta = angle_of_diamond(a * ddiamond, &dtheta_ddiamond);
        const double dtheta = ddiamond * dtheta_ddiamond;  // one cell's θ-derivative scale at this node
        VectorXd u(2), normal(2);
        u << std::cos(theta), std::sin(theta);
        normal << -std::sin(theta), std::cos(theta);
        const RayNodes ray = trace_ray(p, u, nodes);
        if (ray.fold) throw fold_error(*ray.fold);
        for (int m = 0; m < magnitudes; ++m) {
            const OptimalPoint& at = ray.nodes[static_cast<std::size_t>(m)];
            ray_residual[ray_index] = std::max(ray_residual[ray_index], at.residual);
            const EquilibratedLu& lu = ray.factors[static_cast<std::size_t>(m)];  // J at the node, from the trace
            const VectorXd z_s = sensitivity(lu, u);
            const VectorXd z_theta = sensitivity(lu, nodes[static_cast<std::size_t>(m)] * normal);
            VectorXd rhs = VectorXd::Zero(s + k);
            rhs.tail(k) = normal;
            const VectorXd z_s_theta = second_sensitivity(p, lu, z_s, z_theta, rhs);
            const std::size_t node = table.node(static_cast<std::size_t>(a), m);
            table.vector(node, 0) = at.currents;
            table.vector(node, 1) = h * z_s.head(s);
            table.vector(node, 2) = dtheta * z_theta.head(s);
            table.vector(node, 3) = h * dtheta * z_s_theta.head(s);
        }
    });
    for (double r : ray_residual) table.max_residual = std::max(table.max_residual, r);
    return table;
}

std::size_t PowerOptimalTable::node_count() const {
    return dof_count == 2 ? static_cast<std::size_t>(angles) * static_cast<std::size_t>(magnitudes)
                          : static_cast<std::size_t>(2 * magnitudes - 1);
}

std::size_t PowerOptimalTable::node(std::size_t direction, int magnitude) const {
    const auto m = static_cast<std::size_t>(magnitude), M = static_cast<std::size_t>(magnitudes);
    if (dof_count == 2) return direction * M + m;
    return direction == 0 ? M - 1 + m : M - 1 - m;
}

VectorXd PowerOptimalTable::force_at(std::size_t node) const {
    const double h = step();
    VectorXd force(dof_count);
    if (dof_count == 2) {
        const auto a = static_cast<int>(node) / magnitudes, m = static_cast<int>(node) % magnitudes;
        const double theta = angle_of_diamond(a * 4.0 / angles, nullptr);
        force << m * h * std::cos(theta), m * h * std::sin(theta);
    } else {
        force << -force_max + static_cast<double>(node) * h;
    }
    return force;
}

Eigen::Map<const VectorXd> PowerOptimalTable::vector(std::size_t node, std::size_t which) const {
    const auto s = static_cast<std::size_t>(set_count);
    return Eigen::Map<const VectorXd>(values.data() + (node * vectors_per_node() + which) * s, set_count);
}

Eigen::Map<VectorXd> PowerOptimalTable::vector(std::size_t node, std::size_t which) {
    const auto s = static_cast<std::size_t>(set_count);
    return Eigen::Map<VectorXd>(values.data() + (node * vectors_per_node() + which) * s, set_count);
}

// The runtime's look-up (ambc/interpolation.hpp), at the table's sizes.
VectorXd interpolate_table(const PowerOptimalTable& t, const VectorXd& force) {
    VectorXd out(t.set_count);
    const auto sets = static_cast<std::size_t>(t.set_count), magnitudes = static_cast<std::size_t>(t.magnitudes);
    const double h = t.force_max / (t.magnitudes - 1);
    if (t.dof_count == 1)
        ambc::detail::hermite_line(t.values.data(), sets, 2 * magnitudes - 1, -t.force_max, h, force(0), out.data());
    else
        ambc::detail::hermite_polar(t.values.data(), sets, static_cast<std::size_t>(t.angles), magnitudes, h, force(0),
                                    force(1), out.data());
    return out;
}

void check_interpolation(const PowerOptimalProblem& p, PowerOptimalTable& t, int per_cell) {
    const auto force_of = [&](const VectorXd& i) {
        VectorXd f(p.dof_count());
        for (Eigen::Index j = 0; j < p.dof_count(); ++j) f(j) = i.dot(p.Y[static_cast<std::size_t>(j)] * i);
        return f;
    };
    double worst = 0;
    VectorXd worst_force;
    int samples = 0;
    const auto sample = [&](const VectorXd& f) {
        const double error = (force_of(interpolate_table(t, f)) - f).norm() / t.force_max;
        ++samples;
        if (error > worst) {
            worst = error;
            worst_force = f;
        }
    };
    // Offsets inside a cell: never on a node, where the table is exact.
    const auto offset = [&](int q) { return (q + 0.5) / per_cell; };
    const double h = t.force_max / (t.magnitudes - 1);
    if (t.dof_count == 1) {
        for (int m = 0; m < 2 * t.magnitudes - 2; ++m)
            for (int q = 0; q < per_cell; ++q) sample(VectorXd::Constant(1, -t.force_max + (m + offset(q)) * h));
    } else {
        const double cell = 4.0 / t.angles;
        for (int a = 0; a < t.angles; ++a)
            for (int qa = 0; qa <= per_cell; ++qa) {
                // qa = per_cell: the node's own direction (its radial cells only).
                const double theta = angle_of_diamond((a + (qa < per_cell ? offset(qa) : 0.0)) * cell, nullptr);
                for (int m = 0; m < t.magnitudes - 1; ++m)
                    for (int q = 0; q < per_cell; ++q) {
                        const double s = (m + offset(q)) * h;
                        VectorXd f(2);
                        f << s * std::cos(theta), s * std::sin(theta);
                        sample(f);
                    }
                // The rim, where the map is steepest.
                VectorXd f(2);
                f << t.force_max * std::cos(theta), t.force_max * std::sin(theta);
                sample(f);
            }
    }
    t.max_force_error = worst;
    t.interpolation_samples = samples;
    if (worst > table_force_tolerance) {
        throw PowerOptimalError(fmt::format(
            "the interpolated table misses the requested force by {:.3g}% of force_max at force {}, more than the "
            "{:.3g}% it must meet: raise 'angles' or 'magnitudes', or lower 'force_max'",
            100 * worst, direction_text(p, worst_force, 6), 100 * table_force_tolerance));
    }
}

}  // namespace ambc::solve

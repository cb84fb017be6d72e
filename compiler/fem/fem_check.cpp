#include "fem/fem_check.hpp"

#include <fmt/format.h>

#include <chrono>
#include <sstream>
#include <cmath>
#include <stdexcept>

#include "model/pole_path.hpp"
#include "solve/nominal.hpp"

namespace ambc::fem {

namespace {

using GiNaC::ex;

double value_at(const ex& e, const GiNaC::exmap& at) {
    const ex v = e.subs(at, GiNaC::subs_options::no_pattern).evalf();
    if (!GiNaC::is_a<GiNaC::numeric>(v)) throw std::logic_error("fem: an expression did not evaluate to a number");
    return GiNaC::ex_to<GiNaC::numeric>(v).to_double();
}

// The dofs that move the rotor in the plane: ∂g_k/∂q_j = -u_k·d_j for every
// pole k, with d_j the rotor's displacement per unit of q_j. A dof the gaps do
// not depend on is held at nominal; one they depend on otherwise (a tilt, an
// axial dof) cannot be drawn in a cross-section.
void find_plane_dofs(const model::MagneticModel& model, const CrossSection& section, FemCheck& check,
                     std::vector<std::size_t>& indices) {
    const std::size_t n = model.pole_count;
    Eigen::MatrixXd U(n, 2);
    for (std::size_t k = 0; k < n; ++k) U.row(static_cast<Eigen::Index>(k)) << std::cos(section.pole_angles[k]), std::sin(section.pole_angles[k]);
    for (std::size_t j = 0; j < model.dof_count; ++j) {
        Eigen::VectorXd gradient(n);
        for (std::size_t k = 0; k < n; ++k)
            gradient(static_cast<Eigen::Index>(k)) = solve::to_double(model.gap_gradient[j][k].subs(model.nominal));
        const double scale = gradient.cwiseAbs().maxCoeff();
        if (scale == 0) continue;
        const Eigen::Vector2d d = U.colPivHouseholderQr().solve(-gradient);
        const double residual = (U * d + gradient).cwiseAbs().maxCoeff();
        const auto& dof = model.actuator.dofs[j];
        if (dof.kind != ir::DofKind::translation || residual > 1e-9 * scale)
            throw SpecError(dof.where, fmt::format("`ambc fem` models a cross-section: dof '{}' changes the gaps, but not as "
                                                   "a translation of the rotor in the plane of the poles (g = g0 - x cos(theta) "
                                                   "- y sin(theta))",
                                                   dof.name));
        check.plane_dofs.push_back(dof.name);
        check.dof_directions.push_back({d(0), d(1)});
        indices.push_back(j);
    }
    if (indices.empty())
        throw SpecError(model.actuator.geometry->where, "`ambc fem` needs a dof that moves the rotor; the gaps depend on none");
}

}  // namespace

IronPermeability iron_permeability(const ir::Actuator& actuator) {
    if (actuator.iron.permeability) return {solve::to_double(*actuator.iron.permeability), "iron.permeability"};
    return {default_relative_permeability,
            "the spec gives no iron.permeability (its circuit has ideal iron); the FE model takes this high default"};
}

namespace {

// Exact rational for a double, so the re-derived model stays exact (a
// floating-point literal stops GiNaC's exact simplification).
ex exact(double v) { return GiNaC::numeric(static_cast<long>(std::llround(v * 1e9)), 1000000000L); }

// Each pole's iron in series with its gap, as model/pole_path.hpp lumps it:
// its leg, half the back-iron arc to each neighbour and half the journal's,
// each scaled from its own cross-section to the pole's area.
double iron_path_length(const CrossSection& s) {
    const double n = static_cast<double>(s.pole_angles.size());
    const double pole_area = s.pole_width * s.stack_length;
    const double yoke_mid = s.bore_radius + s.slot_depth + s.back_iron / 2;
    const double journal_depth = s.rotor_radius - s.shaft_radius;
    const double journal_mid = s.rotor_radius - journal_depth / 2;
    const double arc = 2 * M_PI / n;  // between neighbours, on average
    return s.slot_depth + arc / 2 * yoke_mid * pole_area / (s.back_iron * s.stack_length) +
           arc / 2 * journal_mid * pole_area / (journal_depth * s.stack_length);
}

double fringing_reach(const CrossSection& s) {
    const std::size_t n = s.pole_angles.size();
    double narrowest = 2 * M_PI;
    for (std::size_t k = 0; k < n; ++k) {
        double spacing = std::remainder(s.pole_angles[(k + 1) % n] - s.pole_angles[k], 2 * M_PI);
        if (n == 1) spacing = 2 * M_PI;
        narrowest = std::min(narrowest, std::abs(spacing));
    }
    return std::max((narrowest * s.bore_radius - s.pole_width) / 2, s.gap);
}

struct FitPoint {
    std::vector<double> circuit;  // per plane dof
    // The circuit's magnetic energy without slot leakage, sum_j D_jj B_j^2
    // (eq 11 with each pole's path, model/pole_path.hpp) [J], and what one
    // henry of leakage between each two neighbouring poles adds to it,
    // 1/2 sum (N_a I_a - N_b I_b)^2 [A^2].
    double energy = 0, leakage_energy_per_henry = 0;
};

std::vector<FitPoint> circuit_forces(const ir::Actuator& actuator, const std::vector<std::size_t>& plane,
                                     const std::vector<PointResult>& points) {
    const model::MagneticModel m = model::derive(actuator);
    std::vector<FitPoint> out;
    for (const auto& p : points) {
        GiNaC::exmap at;
        for (std::size_t j = 0; j < m.dof_count; ++j) at[m.position[j]] = p.position[j];
        for (std::size_t i = 0; i < m.current_count; ++i) at[m.currents[i]] = p.currents[i];
        FitPoint f;
        for (std::size_t q : plane) f.circuit.push_back(value_at(m.force[q], at));
        std::vector<double> mmf(m.pole_count);
        for (std::size_t j = 0; j < m.pole_count; ++j) {
            const double b = value_at(m.flux[j], at);
            f.energy += value_at(m.energy_diagonal[j], at) * b * b;
            mmf[j] = solve::to_double(actuator.poles[j].turns) * value_at(m.pole_currents[j], at);
        }
        for (const auto& circuit : actuator.circuits)
            for (const auto& [a, b] : model::neighbouring_poles(circuit))
                f.leakage_energy_per_henry += 0.5 * std::pow(mmf[static_cast<std::size_t>(a)] - mmf[static_cast<std::size_t>(b)], 2);
        out.push_back(f);
    }
    return out;
}

double relative_rms(const std::vector<FitPoint>& circuit, const std::vector<PointResult>& points) {
    double error = 0, norm = 0;
    for (std::size_t k = 0; k < points.size(); ++k)
        for (std::size_t q = 0; q < points[k].fe_force.size(); ++q) {
            error += std::pow(circuit[k].circuit[q] - points[k].fe_force[q], 2);
            norm += std::pow(points[k].fe_force[q], 2);
        }
    return std::sqrt(error / norm);
}

// Largest | |F_circ| / |F_FE| - 1 | over the points whose force is not a zero's round-off.
double worst_ratio(const std::vector<FitPoint>& circuit, const std::vector<PointResult>& points) {
    double scale = 0;
    for (const auto& p : points) scale = std::max(scale, std::hypot(p.fe.force_x, p.fe.force_y));
    double worst = 0;
    for (std::size_t k = 0; k < points.size(); ++k) {
        double c = 0, f = 0;
        for (std::size_t q = 0; q < points[k].fe_force.size(); ++q) {
            c += circuit[k].circuit[q] * circuit[k].circuit[q];
            f += points[k].fe_force[q] * points[k].fe_force[q];
        }
        if (std::sqrt(f) < 0.05 * scale) continue;
        worst = std::max(worst, std::abs(std::sqrt(c / f) - 1));
    }
    return worst;
}

CircuitFit fit_circuit(const FemCheck& check, const ir::Actuator& spec_actuator, const std::vector<std::size_t>& plane,
                       const std::vector<FitPoint>& before) {
    CircuitFit fit;
    const CrossSection& s = check.section;
    ir::Actuator base = spec_actuator;
    if (!base.iron.permeability) {
        fit.iron_added = true;
        fit.path_length = iron_path_length(s);
        base.iron.permeability = exact(check.iron.relative);
        base.iron.path_lengths.assign(base.poles.size(), exact(fit.path_length));
        base.iron.path_areas.clear();
        for (const auto& pole : base.poles) base.iron.path_areas.push_back(pole.area);
    }
    // Each pole's fringe reaches half its narrower slot's opening at the bore,
    // where the neighbour's fringe meets it. The cross-section has no stack
    // ends, so the fitted circuit has none either (ir::Fringing::stack_ends).
    fit.reach = fringing_reach(s);
    const auto with_factor = [&](double k) {
        ir::Actuator a = base;
        ir::Fringing f;
        f.factor = exact(k);
        f.widths.assign(a.poles.size(), a.geometry->pole_width);
        f.lengths.assign(a.poles.size(), a.geometry->stack_length);
        f.reaches.assign(a.poles.size(), exact(fit.reach));
        f.stack_ends = false;
        f.where = a.geometry->where;
        a.fringing = f;
        ++fit.models_derived;
        return circuit_forces(a, plane, check.points);
    };
    // Golden section on [0, 3]: the force grows monotonically with k, so the
    // squared error is unimodal in it.
    const double phi = (std::sqrt(5.0) - 1) / 2;
    double lo = 0, hi = 3;
    double x1 = hi - phi * (hi - lo), x2 = lo + phi * (hi - lo);
    double f1 = relative_rms(with_factor(x1), check.points), f2 = relative_rms(with_factor(x2), check.points);
    while (hi - lo > 2e-3) {
        if (f1 < f2) {
            hi = x2; x2 = x1; f2 = f1; x1 = hi - phi * (hi - lo); f1 = relative_rms(with_factor(x1), check.points);
        } else {
            lo = x1; x1 = x2; f1 = f2; x2 = lo + phi * (hi - lo); f2 = relative_rms(with_factor(x2), check.points);
        }
    }
    fit.factor = std::round((lo + hi) / 2 * 1000) / 1000;
    // An FE force below the circuit's even with the iron added leaves the best
    // k at 0: fringing only adds force, and the difference is elsewhere
    // (saturation, which linear FE iron has not, or an iron path longer than
    // the one estimated from the geometry).
    if (fit.factor <= 2e-3 || fit.factor >= 3 - 2e-3) fit.at_bound = true;
    if (fit.factor <= 2e-3) fit.factor = 0;
    fit.rms_iron_only = fit.iron_added ? relative_rms(with_factor(0), check.points) : relative_rms(before, check.points);
    const auto after = with_factor(fit.factor);
    fit.rms_before = relative_rms(before, check.points);
    fit.rms_after = relative_rms(after, check.points);
    fit.worst_before = worst_ratio(before, check.points);
    fit.worst_after = worst_ratio(after, check.points);
    // Slot leakage changes no force, but the coils' flux: the FE energy left
    // over by the fitted circuit is, in the circuit's terms, 1/2 P_L sum
    // (N_a I_a - N_b I_b)^2 over neighbouring poles (ir::Leakage), linear in
    // P_L, so least squares gives it directly. Only the 2-D slot's share: end
    // windings, outside the section, leak too.
    {
        double num = 0, den = 0, e_before = 0, norm = 0;
        for (std::size_t k = 0; k < check.points.size(); ++k) {
            const double rest = check.points[k].fe.energy - after[k].energy;
            num += rest * after[k].leakage_energy_per_henry;
            den += std::pow(after[k].leakage_energy_per_henry, 2);
            e_before += rest * rest;
            norm += std::pow(check.points[k].fe.energy, 2);
        }
        fit.leakage = den > 0 ? std::max(0.0, num / den) : 0.0;
        double e_after = 0;
        for (std::size_t k = 0; k < check.points.size(); ++k)
            e_after += std::pow(check.points[k].fe.energy - after[k].energy - fit.leakage * after[k].leakage_energy_per_henry, 2);
        fit.energy_rms_before = norm > 0 ? std::sqrt(e_before / norm) : 0.0;
        fit.energy_rms_after = norm > 0 ? std::sqrt(e_after / norm) : 0.0;
        for (std::size_t k = 0; k < check.points.size(); ++k)
            fit.leakage_share = std::max(fit.leakage_share, fit.leakage * after[k].leakage_energy_per_henry /
                                                                std::max(check.points[k].fe.energy, 1e-300));
    }
    // K_i and K_x of the fitted model, by the same stencils as before.
    const auto find = [&](const std::string& label) -> std::optional<std::size_t> {
        for (std::size_t k = 0; k < check.points.size(); ++k)
            if (check.points[k].point.label == label) return k;
        return std::nullopt;
    };
    for (std::size_t r = 0; r < check.plane_dofs.size(); ++r) {
        const std::string& dof = check.plane_dofs[r];
        const auto plus = find("nominal, bias + control " + dof), minus = find("nominal, bias - control " + dof);
        for (const auto& d0 : check.current_gain)
            if (d0.dof == dof && plus && minus) {
                Derivative d = d0;
                d.circuit = d0.circuit * (after[*plus].circuit[r] - after[*minus].circuit[r]) /
                            (before[*plus].circuit[r] - before[*minus].circuit[r]);
                d.circuit_exact = d.circuit;
                fit.current_gain.push_back(d);
            }
        for (const auto& d0 : check.position_stiffness)
            if (d0.dof == dof) {
                std::optional<std::size_t> up, down;
                for (std::size_t k = 0; k < check.points.size(); ++k) {
                    const auto& label = check.points[k].point.label;
                    if (label.rfind(dof + "+", 0) == 0 && label.find(", bias") != std::string::npos &&
                        label.size() == label.find(", bias") + 6)
                        up = k;
                    if (label.rfind(dof + "-", 0) == 0 && label.find(", bias") != std::string::npos &&
                        label.size() == label.find(", bias") + 6)
                        down = k;
                }
                if (!up || !down) continue;
                Derivative d = d0;
                d.circuit = d0.circuit * (after[*up].circuit[r] - after[*down].circuit[r]) /
                            (before[*up].circuit[r] - before[*down].circuit[r]);
                d.circuit_exact = d.circuit;
                fit.position_stiffness.push_back(d);
            }
    }
    std::string snippet;
    if (fit.iron_added)
        snippet += fmt::format("iron:\n  permeability: {}   # the FE model's\n  path_length: {:.4g}   # leg + half the "
                               "back-iron and journal arcs, at the pole's area [m]\n",
                               check.iron.relative, fit.path_length);
    snippet += fmt::format("fringing: {{factor: {}, width: {:.6g}, length: {:.6g}, reach: {:.4g}}}   # fitted on the "
                           "2-D section; the stack ends fringe by the same k\n",
                           fit.factor, s.pole_width, s.stack_length, fit.reach);
    snippet += fmt::format("leakage: {{permeance: {:.4g}}}   # [H] the slots' share, from the FE energy\n", fit.leakage);
    fit.snippet = snippet;
    return fit;
}

}  // namespace

FemCheck run_fem_check(const Compilation& compilation, const FemOptions& options, Progress* progress) {
    const auto started = std::chrono::steady_clock::now();
    const model::MagneticModel& model = compilation.model;
    const solve::NominalModel& nominal = compilation.nominal;
    const ir::Actuator& actuator = model.actuator;
    if (!actuator.geometry)
        throw SpecError(actuator.where,
                        "`ambc fem` needs a `geometry:` block (rotor_radius, pole_width, slot_depth, back_iron, stack_length)");
    FemCheck check;
    check.spec = actuator.spec_basename;
    check.name = actuator.name;
    check.options = options;
    check.section = cross_section(actuator);
    check.iron = iron_permeability(actuator);
    if (options.relative_permeability)
        check.iron = {*options.relative_permeability, "set by the caller"};
    const CrossSection& section = check.section;
    std::vector<std::size_t> plane;
    find_plane_dofs(model, section, check, plane);

    const std::size_t n = model.pole_count, m = model.current_count;
    // Bias: pole currents, then the independent currents that make them.
    Eigen::VectorXd pole_bias(n);
    const auto* base = compilation.linearization && !compilation.linearization->cases.empty() &&
                               compilation.linearization->cases[0].feasible
                           ? &compilation.linearization->cases[0]
                           : nullptr;
    if (base) {
        pole_bias = base->K * base->W.col(0) * base->bias;
        check.bias_source = fmt::format("the bias linearization's base case (c0 = {:.6g}, eq 28)", base->bias);
    } else {
        for (std::size_t k = 0; k < n; ++k) pole_bias(static_cast<Eigen::Index>(k)) = k % 2 == 0 ? 1.0 : -1.0;
        check.bias_source = "no bias linearization in the spec: +-1 A alternating on the poles in spec order";
    }
    const Eigen::VectorXd bias = nominal.K.colPivHouseholderQr().solve(pole_bias);
    if (bias.norm() == 0) throw SpecError(actuator.geometry->where, "`ambc fem`: the bias currents make no flux");

    // Control: the least-norm current change with ∂F/∂Î ΔÎ along each plane dof.
    Eigen::MatrixXd J(static_cast<Eigen::Index>(plane.size()), static_cast<Eigen::Index>(m));
    for (std::size_t r = 0; r < plane.size(); ++r) J.row(static_cast<Eigen::Index>(r)) = 2 * (nominal.X[plane[r]] * bias).transpose();
    const Eigen::MatrixXd J_pinv = J.completeOrthogonalDecomposition().pseudoInverse();
    const double step = options.control * bias.norm();
    std::vector<Eigen::VectorXd> control;
    for (std::size_t r = 0; r < plane.size(); ++r) {
        Eigen::VectorXd d = J_pinv.col(static_cast<Eigen::Index>(r));
        if (d.norm() == 0) throw SpecError(actuator.geometry->where, "`ambc fem`: the bias gives no force gain along dof " + check.plane_dofs[r]);
        control.push_back(d.normalized());
    }

    // The points: positions x currents.
    struct Position { std::string label; std::vector<double> dofs; };
    std::vector<Position> positions;
    std::vector<double> nominal_dofs;
    for (const auto& dof : actuator.dofs) nominal_dofs.push_back(solve::to_double(dof.nominal));
    positions.push_back({"nominal", nominal_dofs});
    std::vector<double> dof_step;
    for (std::size_t r = 0; r < plane.size(); ++r) {
        const double length = std::hypot(check.dof_directions[r][0], check.dof_directions[r][1]);
        dof_step.push_back(options.displacement * section.gap / length);
        for (int sign : {+1, -1}) {
            Position p{fmt::format("{}{:+.3g}", check.plane_dofs[r], sign * dof_step[r]), nominal_dofs};
            p.dofs[plane[r]] += sign * dof_step[r];
            positions.push_back(p);
        }
    }
    struct Currents { std::string label; Eigen::VectorXd value; };
    std::vector<Currents> currents{{"bias", bias}};
    for (std::size_t r = 0; r < plane.size(); ++r)
        for (int sign : {+1, -1})
            currents.push_back({fmt::format("bias {} control {}", sign > 0 ? "+" : "-", check.plane_dofs[r]),
                                bias + sign * step * control[r]});
    std::vector<std::pair<std::size_t, std::size_t>> grid;  // (position, currents)
    if (options.small) grid = {{0, 0}, {0, 1}, {1, 0}};
    else
        for (std::size_t p = 0; p < positions.size(); ++p)
            for (std::size_t c = 0; c < currents.size(); ++c) grid.emplace_back(p, c);

    std::vector<OperatingPoint> fe_points;
    for (const auto& [p, c] : grid) {
        PointResult r;
        r.position = positions[p].dofs;
        r.currents.assign(currents[c].value.data(), currents[c].value.data() + m);
        GiNaC::exmap at;
        for (std::size_t j = 0; j < model.dof_count; ++j) at[model.position[j]] = r.position[j];
        for (std::size_t i = 0; i < m; ++i) at[model.currents[i]] = r.currents[i];
        double x = 0, y = 0;
        for (std::size_t q = 0; q < plane.size(); ++q) {
            const double delta = r.position[plane[q]] - nominal_dofs[plane[q]];
            x += check.dof_directions[q][0] * delta;
            y += check.dof_directions[q][1] * delta;
        }
        for (std::size_t q = 0; q < plane.size(); ++q) r.circuit_force.push_back(value_at(model.force[plane[q]], at));
        for (std::size_t k = 0; k < n; ++k) r.circuit_flux_density.push_back(value_at(model.flux[k], at));
        const Eigen::VectorXd pole_currents = nominal.K * currents[c].value;
        r.point.label = positions[p].label + ", " + currents[c].label;
        r.point.rotor_x = x;
        r.point.rotor_y = y;
        for (std::size_t k = 0; k < n; ++k)
            r.point.ampere_turns.push_back(solve::to_double(actuator.poles[k].turns) * pole_currents(static_cast<Eigen::Index>(k)));
        fe_points.push_back(r.point);
        check.points.push_back(std::move(r));
    }

    TemporaryFolder work;
    MeshOptions mesh{options.mesh};
    std::vector<Solution> solutions;
    {
        ProgressStage stage(progress, check.spec, fmt::format("solving {} operating points with gmsh and GetDP", fe_points.size()));
        solutions = solve_points(section, fe_points, mesh, check.iron.relative, work.path(), options.parallel, progress,
                                 options.time_limit);
    }
    double solve_seconds = 0;
    for (std::size_t k = 0; k < solutions.size(); ++k) {
        auto& r = check.points[k];
        r.fe = solutions[k];
        solve_seconds += r.fe.seconds;
        for (std::size_t q = 0; q < plane.size(); ++q)
            r.fe_force.push_back(check.dof_directions[q][0] * r.fe.force_x + check.dof_directions[q][1] * r.fe.force_y);
    }
    check.seconds_per_solve = solve_seconds / static_cast<double>(solutions.size());

    const auto index_of = [&](std::size_t p, std::size_t c) -> std::optional<std::size_t> {
        for (std::size_t k = 0; k < grid.size(); ++k)
            if (grid[k] == std::make_pair(p, c)) return k;
        return std::nullopt;
    };
    for (std::size_t r = 0; r < plane.size(); ++r) {
        const auto plus_c = index_of(0, 1 + 2 * r), minus_c = index_of(0, 2 + 2 * r);
        if (plus_c && minus_c) {
            Derivative d{check.plane_dofs[r]};
            d.circuit = (check.points[*plus_c].circuit_force[r] - check.points[*minus_c].circuit_force[r]) / (2 * step);
            d.fe = (check.points[*plus_c].fe_force[r] - check.points[*minus_c].fe_force[r]) / (2 * step);
            d.circuit_exact = 2 * control[r].dot(nominal.X[plane[r]] * bias);
            check.current_gain.push_back(d);
        }
        const auto plus_p = index_of(1 + 2 * r, 0), minus_p = index_of(2 + 2 * r, 0);
        if (plus_p && minus_p) {
            Derivative d{check.plane_dofs[r]};
            d.circuit = (check.points[*plus_p].circuit_force[r] - check.points[*minus_p].circuit_force[r]) / (2 * dof_step[r]);
            d.fe = (check.points[*plus_p].fe_force[r] - check.points[*minus_p].fe_force[r]) / (2 * dof_step[r]);
            d.circuit_exact = bias.dot(nominal.dX[plane[r]][plane[r]] * bias);
            check.position_stiffness.push_back(d);
        }
        // Energy: F_r at (nominal, bias + control r) against ∂W/∂q_r at those currents.
        const auto centre = index_of(0, 1 + 2 * r), up = index_of(1 + 2 * r, 1 + 2 * r), down = index_of(2 + 2 * r, 1 + 2 * r);
        if (centre && up && down) {
            Derivative d{check.plane_dofs[r]};
            d.fe = (check.points[*up].fe.energy - check.points[*down].fe.energy) / (2 * dof_step[r]);
            d.circuit = check.points[*centre].fe_force[r];  // here: the Maxwell-stress force
            d.circuit_exact = check.points[*centre].circuit_force[r];
            check.energy_force.push_back(d);
        }
    }

    if (options.fit) {
        ProgressStage stage(progress, check.spec, "fitting the circuit's fringing factor to the FE forces");
        std::vector<FitPoint> before;
        for (const auto& p : check.points) before.push_back(FitPoint{p.circuit_force});
        check.fit = fit_circuit(check, actuator, plane, before);
    }

    if (options.convergence) {
        const std::size_t k = grid.size() > 1 ? 1 : 0;
        MeshOptions fine{options.mesh / 2};
        Solution s;
        {
            ProgressStage stage(progress, check.spec, "solving one point again at half the mesh size");
            s = solve_point(section, fe_points[k], fine, check.iron.relative, work.path() / "convergence", options.time_limit);
        }
        const auto& coarse = check.points[k].fe;
        check.convergence_point = fe_points[k].label;
        check.convergence_change = std::hypot(s.force_x - coarse.force_x, s.force_y - coarse.force_y) /
                                   std::hypot(coarse.force_x, coarse.force_y);
        check.convergence_b_change =
            std::abs(s.poles[0].mean_flux_density - coarse.poles[0].mean_flux_density) / std::abs(s.poles[0].mean_flux_density);
        check.convergence_nodes = s.nodes;
    }
    check.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    return check;
}

namespace {

double ratio(double fe, double circuit) { return circuit != 0 ? fe / circuit : std::nan(""); }

nlohmann::ordered_json derivatives_json(const std::vector<Derivative>& list, const char* circuit_key, const char* exact_key) {
    auto a = nlohmann::ordered_json::array();
    for (const auto& d : list)
        a.push_back({{"dof", d.dof}, {circuit_key, d.circuit}, {"fe", d.fe}, {exact_key, d.circuit_exact},
                     {"ratio", ratio(d.fe, d.circuit)}});
    return a;
}

}  // namespace

namespace {

// The largest circuit force of any point: forces below 1e-9 of it are
// round-off of a zero, and ratios of forces below 1e-3 of it mean nothing.
double force_scale(const FemCheck& c) {
    double scale = 0;
    for (const auto& p : c.points)
        for (double f : p.circuit_force) scale = std::max(scale, std::abs(f));
    return scale;
}

}  // namespace

nlohmann::ordered_json fem_json(const FemCheck& c) {
    nlohmann::ordered_json j;
    j["spec"] = emit::text::json_string(c.spec);  // the full file name, as UTF-8
    j["name"] = c.name;
    const auto& s = c.section;
    j["geometry"] = {{"rotor_radius", s.rotor_radius}, {"bore_radius", s.bore_radius},  {"gap", s.gap},
                     {"pole_width", s.pole_width},     {"slot_depth", s.slot_depth},    {"back_iron", s.back_iron},
                     {"stack_length", s.stack_length}, {"shaft_radius", s.shaft_radius}, {"coil_side_width", s.coil_width},
                     {"coil_side_area", s.coil_side_area()}};
    j["iron_relative_permeability"] = c.iron.relative;
    j["iron_relative_permeability_source"] = c.iron.source;
    j["mesh"] = {{"size_in_gap", size_in_gap(s, MeshOptions{c.options.mesh})},
                 {"size_in_gap_per_gap", c.options.mesh},
                 {"size_elsewhere", size_far(s, MeshOptions{c.options.mesh})},
                 {"nodes", c.points.empty() ? 0 : c.points.front().fe.nodes},
                 {"triangles", c.points.empty() ? 0 : c.points.front().fe.triangles}};
    j["force_method"] = "Maxwell stress tensor integrated over an air band in the gap (Arkkio), 0.25 g0 to 0.75 g0 from the rotor";
    j["bias"] = c.bias_source;
    j["plane_dofs"] = c.plane_dofs;
    auto points = nlohmann::ordered_json::array();
    for (const auto& p : c.points) {
        nlohmann::ordered_json o;
        o["label"] = p.point.label;
        o["currents"] = p.currents;
        o["position"] = p.position;
        o["rotor_centre"] = {p.point.rotor_x, p.point.rotor_y};
        o["ampere_turns"] = p.point.ampere_turns;
        o["force_circuit"] = p.circuit_force;
        o["force_fe"] = p.fe_force;
        double nc = 0, nf = 0;
        for (std::size_t k = 0; k < p.circuit_force.size(); ++k) {
            nc += p.circuit_force[k] * p.circuit_force[k];
            nf += p.fe_force[k] * p.fe_force[k];
        }
        o["force_ratio"] = std::sqrt(nc) > 1e-3 * force_scale(c) ? nlohmann::ordered_json(ratio(std::sqrt(nf), std::sqrt(nc)))
                                                                 : nlohmann::ordered_json(nullptr);
        o["flux_density_circuit"] = p.circuit_flux_density;
        std::vector<double> mean, centre;
        for (const auto& f : p.fe.poles) {
            mean.push_back(f.mean_flux_density);
            centre.push_back(f.centre_flux_density);
        }
        o["flux_density_fe_mean"] = mean;
        o["flux_density_fe_centre"] = centre;
        o["energy_fe"] = p.fe.energy;
        o["nodes"] = p.fe.nodes;
        o["seconds"] = p.fe.seconds;
        points.push_back(o);
    }
    j["points"] = points;
    j["current_gain"] = derivatives_json(c.current_gain, "circuit", "circuit_exact");
    j["position_stiffness"] = derivatives_json(c.position_stiffness, "circuit", "circuit_exact");
    auto energy = nlohmann::ordered_json::array();
    for (const auto& d : c.energy_force)
        energy.push_back({{"dof", d.dof}, {"force_fe_stress", d.circuit}, {"force_fe_energy", d.fe},
                          {"force_circuit", d.circuit_exact}});
    j["energy_check"] = energy;
    if (c.options.convergence)
        j["convergence"] = {{"point", c.convergence_point}, {"size_in_gap_per_gap", c.options.mesh / 2},
                            {"nodes", c.convergence_nodes}, {"force_change", c.convergence_change},
                            {"pole1_flux_density_change", c.convergence_b_change}};
    if (c.fit) {
        const auto& f = *c.fit;
        j["fit"] = {{"iron_added", f.iron_added},
                    {"iron_path_length", f.iron_added ? nlohmann::ordered_json(f.path_length) : nlohmann::ordered_json(nullptr)},
                    {"fringing_factor", f.factor},
                    {"fringing_reach", f.reach},
                    {"fringing_factor_at_bound", f.at_bound},
                    {"force_rms_iron_only", f.rms_iron_only},
                    {"force_rms_before", f.rms_before},
                    {"force_rms_after", f.rms_after},
                    {"force_worst_before", f.worst_before},
                    {"force_worst_after", f.worst_after},
                    {"current_gain", derivatives_json(f.current_gain, "circuit", "circuit_exact")},
                    {"position_stiffness", derivatives_json(f.position_stiffness, "circuit", "circuit_exact")},
                    {"leakage_permeance", f.leakage},
                    {"energy_rms_before_leakage", f.energy_rms_before},
                    {"energy_rms_after_leakage", f.energy_rms_after},
                    {"leakage_energy_share_max", f.leakage_share},
                    {"snippet", f.snippet},
                    {"models_derived", f.models_derived}};
    }
    j["seconds_total"] = c.seconds;
    j["seconds_per_solve"] = c.seconds_per_solve;
    return j;
}

std::string fem_table(const FemCheck& c) {
    const double scale = force_scale(c);
    std::string out = fmt::format("{}: finite-element check of the circuit model ({} poles, mu_r = {:g}: {})\n", c.spec,
                                  c.section.pole_angles.size(), c.iron.relative, c.iron.source);
    out += fmt::format("  rotor radius {:g} m, bore {:g} m (g0 = {:g} m), pole width {:g} m, stack {:g} m\n",
                       c.section.rotor_radius, c.section.bore_radius, c.section.gap, c.section.pole_width,
                       c.section.stack_length);
    out += fmt::format("  mesh: {:g} g0 in the gap, {} nodes; bias: {}\n", c.options.mesh,
                       c.points.empty() ? 0 : c.points.front().fe.nodes, c.bias_source);
    out += fmt::format("  {:>3}  {:<34} {:>30}  ", "#", "point", "currents [A]");
    for (const auto& d : c.plane_dofs) out += fmt::format("{:>11} {:>11}  ", "F" + d + " circ", "F" + d + " FE");
    out += fmt::format("{:>11}\n", "|F| FE/circ");
    for (std::size_t k = 0; k < c.points.size(); ++k) {
        const auto& p = c.points[k];
        std::string currents;
        for (std::size_t i = 0; i < p.currents.size() && i < 6; ++i) currents += fmt::format("{}{:.3g}", i ? " " : "", p.currents[i]);
        if (p.currents.size() > 6) currents += " ...";
        out += fmt::format("  {:>3}  {:<34} {:>30}  ", k + 1, p.point.label, currents);
        double nc = 0, nf = 0;
        for (std::size_t q = 0; q < p.circuit_force.size(); ++q) {
            out += fmt::format("{:>11.4g} {:>11.4g}  ", std::abs(p.circuit_force[q]) < 1e-9 * scale ? 0.0 : p.circuit_force[q],
                               p.fe_force[q]);
            nc += p.circuit_force[q] * p.circuit_force[q];
            nf += p.fe_force[q] * p.fe_force[q];
        }
        if (std::sqrt(nc) > 1e-3 * scale) out += fmt::format("{:>11.4f}\n", ratio(std::sqrt(nf), std::sqrt(nc)));
        else out += fmt::format("{:>11}\n", "-");
    }
    if (!c.points.empty()) {
        const auto& p = c.points.front();
        out += "  gap flux density at point 1 [T], circuit / FE mean over the face / FE at its centre:\n";
        for (std::size_t k = 0; k < p.circuit_flux_density.size(); ++k)
            out += fmt::format("    pole {}: {:.4f} / {:.4f} / {:.4f}\n", c.section.pole_numbers[k], p.circuit_flux_density[k],
                               p.fe.poles[k].mean_flux_density, p.fe.poles[k].centre_flux_density);
    }
    for (const auto& d : c.current_gain)
        out += fmt::format("  K_i along {} [N/A]: circuit {:.5g}, FE {:.5g}, FE/circuit {:.4f}\n", d.dof, d.circuit, d.fe,
                           ratio(d.fe, d.circuit));
    for (const auto& d : c.position_stiffness)
        out += fmt::format("  K_x along {} [N/m]: circuit {:.5g} (exact {:.5g}), FE {:.5g}, FE/circuit {:.4f}\n", d.dof,
                           d.circuit, d.circuit_exact, d.fe, ratio(d.fe, d.circuit));
    for (const auto& d : c.energy_force)
        out += fmt::format("  energy check along {}: Maxwell stress {:.5g} N, dW/d{} at constant current {:.5g} N\n", d.dof,
                           d.circuit, d.dof, d.fe);
    if (c.options.convergence)
        out += fmt::format("  mesh convergence at '{}': {:g} g0 in the gap ({} nodes) changes |F| by {:.3g} % and pole {}'s "
                           "mean B by {:.3g} %\n",
                           c.convergence_point, c.options.mesh / 2, c.convergence_nodes, 100 * c.convergence_change,
                           c.section.pole_numbers.front(), 100 * c.convergence_b_change);
    if (c.fit) {
        const auto& f = *c.fit;
        out += fmt::format("  fit over the {} points ({} models derived){}: fringing factor k = {}{}\n", c.points.size(),
                           f.models_derived,
                           f.iron_added ? fmt::format(", with iron of the FE's mu_r on a {:.4g} m path", f.path_length) : "",
                           f.factor,
                           f.at_bound ? (f.factor == 0 ? " (the end of the search: fringing only adds force, and the "
                                                         "FE force is below the circuit's)"
                                                       : " (the end of the search, 3 times the textbook permeance)")
                                      : "");
        if (f.iron_added)
            out += fmt::format("    with that iron alone (k = 0) the rms force error is {:.3g} %\n", 100 * f.rms_iron_only);
        out += fmt::format("    force error, rms over the points: {:.3g} % before, {:.3g} % after; worst |F| ratio off by "
                           "{:.3g} % before, {:.3g} % after\n",
                           100 * f.rms_before, 100 * f.rms_after, 100 * f.worst_before, 100 * f.worst_after);
        for (const auto& d : f.current_gain)
            out += fmt::format("    K_i along {}: fitted circuit {:.5g}, FE/circuit {:.4f}\n", d.dof, d.circuit, ratio(d.fe, d.circuit));
        for (const auto& d : f.position_stiffness)
            out += fmt::format("    K_x along {}: fitted circuit {:.5g}, FE/circuit {:.4f}\n", d.dof, d.circuit, ratio(d.fe, d.circuit));
        out += fmt::format("    slot leakage P_L = {:.4g} H between neighbouring poles, from the FE energy (it changes no "
                           "force): energy rms {:.3g} % without it, {:.3g} % with it; at most {:.3g} % of a point's energy\n",
                           f.leakage, 100 * f.energy_rms_before, 100 * f.energy_rms_after, 100 * f.leakage_share);
        out += "    for the spec:\n";
        std::istringstream lines(f.snippet);
        for (std::string line; std::getline(lines, line);) out += "      " + line + "\n";
    }
    out += fmt::format("  {} solves, {:.2f} s each (mesh and solve), {:.1f} s in all\n", c.points.size(), c.seconds_per_solve,
                       c.seconds);
    return out;
}

emit::Plot fem_plot(const FemCheck& c) {
    emit::Plot plot;
    plot.title = emit::text::shown_file_name(c.spec) + ": force on the rotor, circuit model and finite elements";
    plot.x_label = "operating point";
    plot.x_unit = "";
    plot.y_label = "force";
    plot.y_unit = "N";
    for (std::size_t q = 0; q < c.plane_dofs.size(); ++q) {
        emit::PlotSeries circuit{"F" + c.plane_dofs[q] + " circuit", {}, "N"}, fe{"F" + c.plane_dofs[q] + " FE", {}, "N"};
        for (std::size_t k = 0; k < c.points.size(); ++k) {
            circuit.points.emplace_back(static_cast<double>(k + 1), c.points[k].circuit_force[q]);
            fe.points.emplace_back(static_cast<double>(k + 1), c.points[k].fe_force[q]);
        }
        plot.series.push_back(circuit);
        plot.series.push_back(fe);
    }
    return plot;
}

}  // namespace ambc::fem

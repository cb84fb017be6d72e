#include "solve/power_optimal/power_optimal_inverse.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "ir/physical_constants.hpp"
#include "solve/bias/load_capacity.hpp"
#include "solve/power_optimal/direct_minimisation.hpp"
#include "solve/power_optimal/kkt.hpp"

namespace ambc::solve {

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double two_pi = 2 * std::numbers::pi;

constexpr double mu0() { return ir::mu0_value; }

const ir::PowerOptimalInverse& spec_of(const model::MagneticModel& model) { return *model.actuator.power_optimal; }

int pole_pattern(ir::BiasScheme scheme, int pole) {
    if (scheme == ir::BiasScheme::nsns) return pole % 2 == 0 ? 1 : -1;
    return (pole / 2) % 2 == 0 ? 1 : -1;  // NNSS: {1, 1, −1, −1, …}
}

VectorXd scheme_bias(const model::MagneticModel& model) {
    const auto& spec = spec_of(model);
    const auto& sets = model.actuator.coils.sets;
    const auto& alive = model.coils.alive_sets;
    VectorXd bias(static_cast<Eigen::Index>(alive.size()));
    const char* scheme = spec.scheme == ir::BiasScheme::nsns ? "NSNS" : "NNSS";
    const double magnitude = to_double(*spec.bias_magnitude);
    const auto n = static_cast<int>(model.pole_count);
    if ((spec.scheme == ir::BiasScheme::nsns && n % 2 != 0) || (spec.scheme == ir::BiasScheme::nnss && n % 4 != 0))
        throw BiasError(fmt::format("the {} bias needs a pole count divisible by {}, and this actuator has {} poles",
                                            scheme, spec.scheme == ir::BiasScheme::nsns ? 2 : 4, n));
    for (std::size_t c = 0; c < alive.size(); ++c) {
        const auto& set = sets[static_cast<std::size_t>(alive[c])];
        int sign = 0;
        for (const auto& member : set.members) {
            const int s = member.sign * pole_pattern(spec.scheme, member.pole);
            if (sign != 0 && s != sign)
                throw BiasError(fmt::format(
                    "the {} bias asks opposite currents of the poles of one coil (pole {}): give the bias explicitly",
                    scheme, member.pole + 1));
            sign = s;
        }
        bias(static_cast<Eigen::Index>(c)) = sign * magnitude;
    }
    return bias;
}

}  // namespace

VectorXd linearization_bias(const model::MagneticModel& model, const LinearizationResult* linearization) {
    const auto& spec = spec_of(model);
    if (linearization == nullptr || linearization->cases.empty())
        throw BiasError("bias scheme 'linearization' needs the bias linearization of this actuator, which was not solved");
    const CaseSolution& base = linearization->cases.front();
    if (!base.feasible)
        throw BiasError("the spec's own coils have no bias linearization (" + base.reason +
                        "), so there is no bias column to take: give the bias as a list of currents, NSNS or NNSS");
    // Pole currents of the bias column (eq 28 at F = 0: I = c0 K W_0), then the
    // set currents that drive them: S i = I has an exact solution because K
    // is built from the coil sets.
    const VectorXd pole_currents = base.K * base.W.col(0) * base.bias;
    const MatrixXd set_to_pole = set_to_pole_matrix(model);
    const VectorXd set_currents = set_to_pole.completeOrthogonalDecomposition().solve(pole_currents);
    if ((set_to_pole * set_currents - pole_currents).norm() > 1e-10 * pole_currents.norm())
        throw BiasError("the bias column of the bias linearization is not a combination of the coils' currents");
    const double largest = set_currents.lpNorm<Eigen::Infinity>();
    if (!(largest > 0)) throw BiasError("the bias column of the bias linearization is zero");
    return set_currents * (to_double(*spec.bias_magnitude) / largest);
}

MatrixXd set_to_pole_matrix(const model::MagneticModel& model) {
    return model::set_to_pole(model.actuator, model.coils.alive_sets);
}

std::vector<MatrixXd> set_force_matrices(const model::MagneticModel& model, const NominalModel& nominal) {
    std::vector<MatrixXd> y;
    for (MatrixXd m : nominal.force_matrices(set_to_pole_matrix(model))) {
        m = 0.5 * (m + m.transpose());
        const double scale = m.cwiseAbs().maxCoeff();
        for (Eigen::Index i = 0; i < m.size(); ++i)
            if (std::abs(m.data()[i]) <= 1e-13 * scale) m.data()[i] = 0.0;
        y.push_back(m);
    }
    return y;
}

PowerOptimalProblem power_optimal_problem(const model::MagneticModel& model, const NominalModel& nominal,
                                          const LinearizationResult* linearization) {
    const auto& spec = spec_of(model);
    PowerOptimalProblem p;
    p.Y = set_force_matrices(model, nominal);
    for (const auto& dof : model.actuator.dofs) p.force_names.push_back(dof.name);
    const auto s = static_cast<Eigen::Index>(model.coils.alive_sets.size());
    switch (spec.scheme) {
        case ir::BiasScheme::explicit_vector:
            if (static_cast<Eigen::Index>(spec.bias.size()) != s)
                throw BiasError(fmt::format("the bias has {} entries, but the actuator has {} coils carrying current",
                                                    spec.bias.size(), s));
            p.bias.resize(s);
            for (Eigen::Index c = 0; c < s; ++c) p.bias(c) = to_double(spec.bias[static_cast<std::size_t>(c)]);
            break;
        case ir::BiasScheme::nsns:
        case ir::BiasScheme::nnss: p.bias = scheme_bias(model); break;
        case ir::BiasScheme::linearization: p.bias = linearization_bias(model, linearization); break;
    }
    if (spec.weights.empty()) {
        p.Q = MatrixXd::Identity(s, s);
    } else {
        if (static_cast<Eigen::Index>(spec.weights.size()) != s)
            throw PowerOptimalError(fmt::format("the weighting Q has {} rows, but the actuator has {} coils carrying current",
                                                spec.weights.size(), s));
        p.Q.resize(s, s);
        for (Eigen::Index r = 0; r < s; ++r) {
            const auto& row = spec.weights[static_cast<std::size_t>(r)];
            if (static_cast<Eigen::Index>(row.size()) != s)
                throw PowerOptimalError(fmt::format("row {} of the weighting Q has {} entries, expected {}", r + 1, row.size(), s));
            for (Eigen::Index c = 0; c < s; ++c) p.Q(r, c) = to_double(row[static_cast<std::size_t>(c)]);
        }
    }
    check_bias(p);
    return p;
}

FluxMap flux_map(const model::MagneticModel& model, const NominalModel& nominal) {
    FluxMap flux;
    const auto& a = model.actuator;
    if (!a.iron.saturation) return flux;
    flux.saturation = to_double(*a.iron.saturation);
    // The one iron model of ambc (load_capacity.hpp), in set currents.
    StatorFluxMap stator = stator_flux_map(a);
    flux.per_current = stator.S * nominal.V * set_to_pole_matrix(model);  // T per A of set current
    flux.names = std::move(stator.labels);
    return flux;
}

VectorXd PaperBiasLinearization::currents(const VectorXd& force) const {
    // Eq 28 in the paper's frame, where poles 8 and 1 straddle its x axis at
    // ∓22.5° (Figure 1): horseshoes (8,1), (2,3), (4,5), (6,7). The actuator's
    // force is turned into that frame first.
    static constexpr double w[8][3] = {{1, 1, 0},  {-1, 0, -1}, {1, 0, 1},  {-1, 1, 0},
                                       {1, -1, 0}, {-1, 0, 1},  {1, 0, -1}, {-1, -1, 0}};
    const double gain = 1.0 / std::cos(std::numbers::pi / 8);
    const double c = std::cos(frame_angle), s = std::sin(frame_angle);
    const double f1 = (c * force(0) + s * force(1)) / force_scale;
    const double f2 = (-s * force(0) + c * force(1)) / force_scale;
    VectorXd i(8);
    for (int p = 0; p < 8; ++p) i(p) = 0.5 * (w[p][0] + w[p][1] * gain * f1 + w[p][2] * gain * f2);
    return current_scale * i;
}

std::optional<PaperBiasLinearization> paper_bias_linearization(const model::MagneticModel& model,
                                                               const NominalModel& nominal) {
    const auto& a = model.actuator;
    if (model.pole_count != 8 || model.dof_count != 2 || !a.iron.saturation || a.circuits.size() != 1) return std::nullopt;
    if (model.coils.alive_sets.size() != 8) return std::nullopt;
    const MatrixXd s = set_to_pole_matrix(model);
    if (!s.isIdentity(0)) return std::nullopt;
    const double area = to_double(a.poles[0].area), turns = to_double(a.poles[0].turns), g0 = nominal.gaps(0);
    if (!a.poles[0].angle) return std::nullopt;
    const double first = to_double(*a.poles[0].angle);
    for (std::size_t p = 0; p < 8; ++p) {
        const auto& pole = a.poles[p];
        if (!pole.angle) return std::nullopt;
        const double theta = first + static_cast<double>(p) * std::numbers::pi / 4;
        if (std::abs(std::remainder(to_double(*pole.angle) - theta, two_pi)) > 1e-12) return std::nullopt;
        if (std::abs(to_double(pole.area) - area) > 1e-12 * area || std::abs(to_double(pole.turns) - turns) > 1e-12 * turns ||
            std::abs(nominal.gaps(static_cast<Eigen::Index>(p)) - g0) > 1e-12 * g0)
            return std::nullopt;
        const double gx = to_double(model.gap_gradient[0][p].subs(model.nominal));
        const double gy = to_double(model.gap_gradient[1][p].subs(model.nominal));
        if (std::abs(gx + std::cos(theta)) > 1e-12 || std::abs(gy + std::sin(theta)) > 1e-12) return std::nullopt;
    }
    const double bsat = to_double(*a.iron.saturation);
    return PaperBiasLinearization{g0 * bsat / (mu0() * turns), area * bsat * bsat / mu0(), first - std::numbers::pi / 8};
}

std::optional<VectorXd> set_resistances(const model::MagneticModel& model) {
    const auto& coils = model.actuator.coils;
    if (!coils.resistance) return std::nullopt;
    const double r = to_double(*coils.resistance);
    VectorXd out(static_cast<Eigen::Index>(model.coils.alive_sets.size()));
    for (std::size_t c = 0; c < model.coils.alive_sets.size(); ++c)
        out(static_cast<Eigen::Index>(c)) =
            r * static_cast<double>(coils.sets[static_cast<std::size_t>(model.coils.alive_sets[c])].members.size());
    return out;
}

PowerOptimalSolution solve_power_optimal(const model::MagneticModel& model, const NominalModel& nominal,
                                         const LinearizationResult* linearization) {
    const auto& spec = spec_of(model);
    PowerOptimalSolution out;
    try {
        out.problem = power_optimal_problem(model, nominal, linearization);
        const double force_max = to_double(spec.force_max);
        out.table = build_table(out.problem, force_max, spec.angles, spec.magnitudes);
        check_interpolation(out.problem, out.table);
        out.direct_check = check_table_by_direct_minimisation(out.problem, out.table);
        // Î = K_coils'·c, exact (nominal.hpp); K⁺·T would not be where coils of
        // different sizes have a flux-free combination.
        const MatrixXd k_coils = coil_currents_matrix(model, nominal);
        out.independent_from_set = MatrixXd(static_cast<Eigen::Index>(model.current_count), static_cast<Eigen::Index>(model.coils.alive_sets.size()));
        for (std::size_t c = 0; c < model.coils.alive_sets.size(); ++c)
            out.independent_from_set.col(static_cast<Eigen::Index>(c)) = k_coils.row(model.coils.alive_sets[c]).transpose();
        out.paper = paper_bias_linearization(model, nominal);
        out.resistances = set_resistances(model);

        // Directions of the table (two for one dof).
        const Eigen::Index k = out.problem.dof_count();
        std::vector<VectorXd> directions;
        std::vector<double> angle_of;
        if (k == 1) {
            directions = {VectorXd::Constant(1, 1.0), VectorXd::Constant(1, -1.0)};
            angle_of = {0.0, std::numbers::pi};
        } else {
            for (int a = 0; a < spec.angles; ++a) {
                const double theta = angle_of_diamond(a * 4.0 / spec.angles, nullptr);
                VectorXd u(2);
                u << std::cos(theta), std::sin(theta);
                directions.push_back(u);
                angle_of.push_back(theta);
            }
        }
        const int magnitudes = spec.magnitudes;
        const double h = force_max / (magnitudes - 1);
        std::vector<double> nodes;
        for (int m = 0; m < magnitudes; ++m) nodes.push_back(m * h);

        // Node currents per direction, read back from the table (its node values are exact points).
        const auto node_currents = [&](std::size_t d, int m) -> VectorXd { return out.table.vector(out.table.node(d, m)); };
        const auto cost = [&](const VectorXd& i) { return i.dot(out.problem.Q * i); };
        const auto watts = [&](const VectorXd& i) { return i.dot(out.resistances->asDiagonal() * i); };
        for (int m = 0; m < magnitudes; ++m) {
            PowerLevel level;
            level.force = nodes[static_cast<std::size_t>(m)];
            level.cost_min = std::numeric_limits<double>::infinity();
            level.cost_max = 0;
            for (std::size_t d = 0; d < directions.size(); ++d) {
                const VectorXd i = node_currents(d, m);
                level.cost_min = std::min(level.cost_min, cost(i));
                level.cost_max = std::max(level.cost_max, cost(i));
                if (out.resistances) {
                    level.watts_min = std::min(level.watts_min.value_or(watts(i)), watts(i));
                    level.watts_max = std::max(level.watts_max.value_or(watts(i)), watts(i));
                }
                if (out.paper) {
                    const VectorXd b = out.paper->currents(level.force * directions[d]);
                    level.linearization_cost_min = std::min(level.linearization_cost_min.value_or(cost(b)), cost(b));
                    level.linearization_cost_max = std::max(level.linearization_cost_max.value_or(cost(b)), cost(b));
                    if (out.resistances) {
                        level.linearization_watts_min = std::min(level.linearization_watts_min.value_or(watts(b)), watts(b));
                        level.linearization_watts_max = std::max(level.linearization_watts_max.value_or(watts(b)), watts(b));
                    }
                }
            }
            out.power.push_back(level);
        }

        const FluxMap flux = flux_map(model, nominal);
        // Eq 28 is linear in f: each flux row reaches B_sat at one magnitude.
        const auto linearization_reach = [&](const VectorXd& u) -> std::optional<double> {
            const VectorXd b0 = flux.per_current * out.paper->currents(VectorXd::Zero(2));
            const VectorXd slope = flux.per_current * out.paper->currents(u) - b0;
            double best = std::numeric_limits<double>::infinity();
            for (Eigen::Index r = 0; r < b0.size(); ++r) {
                if (slope(r) == 0) continue;
                for (double target : {flux.saturation, -flux.saturation}) {
                    const double reach = (target - b0(r)) / slope(r);
                    if (reach > 0) best = std::min(best, reach);
                }
            }
            if (!std::isfinite(best)) return std::nullopt;
            return best;
        };
        // No force exceeds every pole at B_sat pulling one way: Σ A B_sat²/(2μ0).
        double flux_force_bound = 0;
        for (const auto& pole : model.actuator.poles) flux_force_bound += to_double(pole.area);
        flux_force_bound *= flux.saturation * flux.saturation / (2 * mu0());
        if (spec.flux_limited)
            out.flux_limited = build_flux_limited_table(out.problem, flux, spec.flux_limited_angles,
                                                        spec.flux_limited_magnitudes.value_or(k == 1 ? 64 : 24),
                                                        flux_force_bound);
        // The reader bounded the tables asked for (ir/inverse.hpp); the
        // flux-limited one's refinement may have added directions since.
        if (out.flux_limited) {
            const auto sets = static_cast<double>(out.problem.set_count());
            const double lanes = static_cast<double>(ambc::padded_lane_count(static_cast<std::size_t>(out.problem.set_count())));
            const double values = 2 * lanes / sets *
                                  static_cast<double>(out.table.values.size() + out.flux_limited->values.size());
            if (values * ir::table_bytes_per_value > static_cast<double>(ir::max_table_header_bytes))
                throw PowerOptimalError(fmt::format(
                    "the flux-limited table, refined to {} directions, makes the power-optimal header about {:.3g} MB, "
                    "more than the {} MB a header may have: lower 'flux_limited_magnitudes' or 'magnitudes'",
                    out.flux_limited->capacity.size(), values * ir::table_bytes_per_value / 1e6,
                    ir::max_table_header_bytes / 1000000));
        }
        if (flux.saturation > 0) {
            for (std::size_t d = 0; d < directions.size(); ++d) {
                DirectionalSaturation sat;
                sat.angle = angle_of[d];
                RayNodes ray;
                for (int m = 0; m < magnitudes; ++m) {
                    const VectorXd i = node_currents(d, m);
                    // Multipliers are not stored in the table: recover them by Newton from the node currents.
                    const VectorXd z0 = VectorXd::Zero(k);
                    ray.nodes.push_back(newton_correct(out.problem, nodes[static_cast<std::size_t>(m)] * directions[d], i,
                                                       m == 0 ? z0 : ray.nodes.back().multipliers));
                }
                if (const auto point = saturation_along(out.problem, flux, directions[d], ray, nodes)) {
                    sat.power_optimal = point->magnitude;
                    sat.power_optimal_limit = point->which;
                }
                if (out.paper) sat.bias_linearization = linearization_reach(directions[d]);
                if (spec.flux_limited) {
                    const auto ray = trace_flux_limited(out.problem, flux, directions[d], flux_force_bound, 200);
                    sat.flux_limited_capacity = ray.capacity;
                    sat.flux_limited_active = ray.active_at_end;
                    if (sat.bias_linearization && ray.capacity >= *sat.bias_linearization) {
                        const auto to_reach =
                            trace_flux_limited(out.problem, flux, directions[d], *sat.bias_linearization, 100);
                        const VectorXd& i = to_reach.currents.back();
                        sat.flux_limited_cost_at_linearization_reach = i.dot(out.problem.Q * i);
                        const VectorXd b = out.paper->currents(*sat.bias_linearization * directions[d]);
                        sat.linearization_cost_at_its_reach = b.dot(out.problem.Q * b);
                    }
                }
                out.saturation.push_back(sat);
            }
            if (out.paper) {
                double capacity = std::numeric_limits<double>::infinity();
                for (int a = 0; a < 1440; ++a) {
                    VectorXd u(2);
                    u << std::cos(a * two_pi / 1440), std::sin(a * two_pi / 1440);
                    capacity = std::min(capacity, linearization_reach(u).value_or(capacity));
                }
                if (std::isfinite(capacity)) out.linearization_capacity = capacity;
            }
        }
    } catch (const BiasError& e) {
        throw SpecError(spec.bias_where, e.what());
    } catch (const PowerOptimalError& e) {
        throw SpecError(spec.where, e.what());
    }
    return out;
}

}  // namespace ambc::solve

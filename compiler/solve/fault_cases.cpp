#include "solve/fault_cases.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <thread>

#include "model/coil_basis.hpp"
#include "solve/bias_linearization.hpp"

namespace ambc::solve {

namespace {

using Eigen::Index;
using Eigen::MatrixXd;

constexpr double pi = 3.14159265358979323846;

// What one case needs that only the (single-threaded) GiNaC side can build.
struct CaseSetup {
    std::vector<int> failed_sets;
    MatrixXd K;
};

std::vector<int> failed_poles_of(const ir::Actuator& a, const std::vector<int>& sets) {
    std::vector<int> poles;
    for (int s : sets)
        for (const auto& member : a.coils.sets[static_cast<std::size_t>(s)].members) poles.push_back(member.pole);
    std::sort(poles.begin(), poles.end());
    return poles;
}

MatrixXd case_K(const ir::Actuator& a, const std::vector<int>& failed_sets) {
    ir::Actuator copy = a;
    copy.coils.failed_poles = failed_poles_of(a, failed_sets);
    return to_double(model::coil_basis(copy).K, {});
}

std::uint64_t case_seed(std::uint64_t seed, const std::vector<int>& failed_sets) {
    std::uint64_t h = seed;
    for (int s : failed_sets) h = (h ^ static_cast<std::uint64_t>(s + 1)) * 0x9E3779B97F4A7C15ull;
    return h;
}

struct Solver {
    const model::MagneticModel& model;
    const NominalModel& nominal;
    const LinearizationResult& result;  // flux map, capacity dofs, saturation
    const ir::Linearization& spec;
    const std::map<Index, LinearizationProgram>& programs;  // by coil count, built on GiNaC's thread

    [[nodiscard]] LinearizationSystem system_for(const MatrixXd& K) const {
        return {programs.at(K.cols()), nominal.force_matrices(K)};
    }

    [[nodiscard]] std::string dof_name(std::size_t j) const { return model.actuator.dofs[j].name; }

    // Fills bias, capacities, limiting element, polar curve for a verified W.
    void evaluate(CaseSolution& c, const MatrixXd& Vs) const {
        const Capacity cap = worst_direction_capacity(Vs, c.W, result.capacity_dofs, result.saturation);
        c.W = balanced(c.W, cap.zeta);
        const double bsat = *result.saturation;
        if (spec.bias)
            c.bias = to_double(*spec.bias);
        else
            c.bias = std::sqrt(*cap.load_capacity);
        // Worst direction at the fixed c0: element i allows (B_sat - c0|Y_i0|) c0 / |Y_if|.
        const MatrixXd Y = Vs * c.W;
        // Symmetric stators tie elements and directions exactly: the first
        // element within rounding of the worst is named, and a bias flux within
        // rounding of zero reads as zero, so the report carries no rounding noise.
        const double bias_noise = 1e-12 * Y.col(0).cwiseAbs().maxCoeff();
        std::vector<double> bounds(static_cast<std::size_t>(Y.rows()), std::numeric_limits<double>::infinity());
        std::vector<double> controls(bounds.size(), 0);
        double worst = std::numeric_limits<double>::infinity();
        for (Index i = 0; i < Y.rows(); ++i) {
            double control = 0;
            for (int k : result.capacity_dofs) control += Y(i, k + 1) * Y(i, k + 1);
            control = std::sqrt(control);
            if (control == 0) continue;
            const auto ui = static_cast<std::size_t>(i);
            controls[ui] = control;
            bounds[ui] = std::max(0.0, bsat - c.bias * std::abs(Y(i, 0))) * c.bias / control;
            worst = std::min(worst, bounds[ui]);
        }
        for (Index i = 0; i < Y.rows(); ++i) {
            const auto ui = static_cast<std::size_t>(i);
            if (!(bounds[ui] <= worst * (1 + 1e-9))) continue;
            c.limiting = ui;
            c.limiting_direction = Eigen::VectorXd(static_cast<Index>(result.capacity_dofs.size()));
            for (std::size_t k = 0; k < result.capacity_dofs.size(); ++k)
                c.limiting_direction(static_cast<Index>(k)) =
                    (Y(i, 0) < -bias_noise ? -1.0 : 1.0) * Y(i, result.capacity_dofs[k] + 1) / controls[ui];
            break;
        }
        c.load_capacity = worst;
        const auto p = static_cast<Index>(model.dof_count);
        c.axis_capacity.clear();
        for (Index k = 0; k < p; ++k) {
            Eigen::VectorXd u = Eigen::VectorXd::Zero(p);
            u(k) = 1;
            const double plus = capacity_along(Vs, c.W, c.bias, u, bsat);
            const double minus = capacity_along(Vs, c.W, c.bias, -u, bsat);
            c.axis_capacity.push_back(std::min(plus, minus));
        }
        c.polar.clear();
        std::vector<int> translations;
        for (std::size_t k = 0; k < model.dof_count; ++k)
            if (model.actuator.dofs[k].kind == ir::DofKind::translation) translations.push_back(static_cast<int>(k));
        if (translations.size() >= 2) {
            for (int step = 0; step < 72; ++step) {
                const double angle = step * 5.0;
                Eigen::VectorXd u = Eigen::VectorXd::Zero(p);
                u(translations[0]) = std::cos(angle * pi / 180);
                u(translations[1]) = std::sin(angle * pi / 180);
                c.polar.push_back({angle, capacity_along(Vs, c.W, c.bias, u, bsat)});
            }
        }
        c.residual = eq27_residual(nominal.force_matrices(c.K), c.W);
        c.capacity_back_iron_unlimited =
            worst_direction_capacity(result.flux_map_without_back_iron.S * nominal.V * c.K, c.W, result.capacity_dofs,
                                     result.saturation)
                .load_capacity;
    }

    // Accepts W only if eq 27 holds (polishing with a few eq 72 steps if rounding drifted).
    std::optional<MatrixXd> verified(const LinearizationSystem& system, MatrixXd W) const {
        if (eq27_residual(system.X(), W) <= eq27_tolerance * 1e-2) return W;
        auto polished = newton_solve(system, std::move(W), 20);
        if (polished.converged) return polished.W;
        return std::nullopt;
    }

    // extra_candidates: pole currents (n x (p+1)) of solutions of other cases.
    // threads: how many may share this case's maximisations (1 when cases run in parallel).
    void solve(CaseSolution& c, const std::vector<MatrixXd>& extra_candidates, unsigned threads) const {
        const auto m = c.K.cols();
        const std::size_t p = model.dof_count;
        if (m == 0) {
            c.reason = "no coil is left to carry current";
            return;
        }
        const LinearizationSystem system = system_for(c.K);
        const auto& X = system.X();
        for (std::size_t j = 0; j < p; ++j) {
            Eigen::SelfAdjointEigenSolver<MatrixXd> eig(X[j]);
            const double scale = eig.eigenvalues().cwiseAbs().maxCoeff();
            const double tol = 1e-12 * std::max(scale, 1e-300);
            if (eig.eigenvalues().minCoeff() >= -tol || eig.eigenvalues().maxCoeff() <= tol) {
                c.reason = "X_" + dof_name(j) + " is semi-definite: the force in " + dof_name(j) +
                           " has one sign only with these coils (§3), so eq 27 has no solution";
                return;
            }
        }
        const MatrixXd Vs = result.flux_map.S * nominal.V * c.K;
        std::vector<MatrixXd> candidates = multistart(system, spec.starts, case_seed(spec.seed, c.failed_sets));
        c.solutions_found = static_cast<int>(candidates.size());
        std::vector<std::string> origins(candidates.size(), "multistart");
        for (const auto& pole_currents : extra_candidates) {
            const auto transferred = exact_transfer(nominal.V, c.K, pole_currents);
            if (!transferred) continue;  // eq 49 has no solution: this case lost flux patterns
            if (auto v = verified(system, *transferred)) {
                candidates.push_back(*v);
                origins.push_back("exact transfer (eq 49-50) from a case with more coils");
            }
        }
        if (candidates.empty()) {
            const auto count = eq27_count(static_cast<std::size_t>(m), p);
            c.reason = "no W satisfies eq 27 to 1e-10 from " + std::to_string(spec.starts) + " starts of eq 69-73";
            if (count.constraints > count.unknowns)
                c.reason += "; eq 27 has " + std::to_string(count.constraints) + " constraints for " +
                            std::to_string(count.unknowns) + " unknowns after removing the scaling freedom of zeta";
            return;
        }
        std::vector<std::pair<double, std::size_t>> ranked;
        for (std::size_t k = 0; k < candidates.size(); ++k)
            ranked.push_back({worst_direction_capacity(Vs, candidates[k], result.capacity_dofs, std::nullopt)
                                  .peak_per_unit_force,
                              k});
        std::stable_sort(ranked.begin(), ranked.end(),
                         [](const auto& a, const auto& b) { return a.first < b.first; });
        const double bsat = *result.saturation;
        c.multistart_capacity = std::pow(bsat / ranked[0].first, 2);
        double best_peak = ranked[0].first;
        MatrixXd best = candidates[ranked[0].second];
        c.origin = origins[ranked[0].second];
        // eq 27's solutions are not connected (§4) and the maximisation is local:
        // it starts from every distinct solution (peaks apart by more than 1e-6).
        std::vector<std::size_t> starts;
        double last = -1;
        for (const auto& [peak, index] : ranked) {
            if (last >= 0 && std::abs(peak - last) <= 1e-6 * last) continue;
            last = peak;
            starts.push_back(index);
        }
        // Independent maximisations, on `threads` threads; the best is picked
        // in rank order afterwards, so the result does not depend on scheduling.
        std::vector<std::optional<MatrixXd>> optimised(starts.size());
        std::atomic<std::size_t> next{0};
        auto work = [&] {
            for (std::size_t k = next++; k < starts.size(); k = next++)
                optimised[k] = verified(system, maximise_capacity(system, Vs, candidates[starts[k]], result.capacity_dofs));
        };
        std::vector<std::thread> helpers;
        for (unsigned t = 1; t < threads && starts.size() > 1; ++t) helpers.emplace_back(work);
        work();
        for (auto& t : helpers) t.join();
        for (std::size_t k = 0; k < starts.size(); ++k) {
            const std::size_t index = starts[k];
            if (const auto& v = optimised[k]) {
                const double p_opt =
                    worst_direction_capacity(Vs, *v, result.capacity_dofs, std::nullopt).peak_per_unit_force;
                if (p_opt < best_peak) {
                    best_peak = p_opt;
                    best = *v;
                    c.origin = origins[index] + ", then maximised over eq 27's solutions";
                }
            }
        }
        c.W = best;
        evaluate(c, Vs);
        if (!(c.residual <= eq27_tolerance)) {  // balancing can only change rounding; never emit a non-solution
            auto v = verified(system, c.W);
            if (!v) {
                c.reason = "the best W lost eq 27 accuracy when balanced";
                return;
            }
            c.W = *v;
            evaluate(c, Vs);
        }
        c.feasible = c.residual <= eq27_tolerance;
        if (!c.feasible) c.reason = "the best W does not satisfy eq 27 to 1e-10";
    }

    // The image of a solved case under a pole permutation, in another case's basis.
    bool solve_by_image(CaseSolution& c, const CaseSolution& from, const std::vector<int>& perm, int from_index) const {
        if (!from.feasible) {
            c.reason = "as for its mirror or rotated image, case " + std::to_string(from_index) + ": " + from.reason;
            c.origin = "symmetry image of case " + std::to_string(from_index);
            return true;
        }
        const MatrixXd I_from = from.K * from.W;
        MatrixXd I = MatrixXd::Zero(I_from.rows(), I_from.cols());
        for (Index i = 0; i < I_from.rows(); ++i) I.row(perm[static_cast<std::size_t>(i)]) = I_from.row(i);
        const LinearizationSystem system = system_for(c.K);
        auto W = exact_transfer(nominal.V, c.K, I);
        if (!W) return false;
        auto normalised = normalise_force_columns(system.X(), *W);
        if (!normalised) return false;
        auto v = verified(system, *normalised);
        if (!v) return false;
        c.W = *v;
        c.multistart_capacity = from.multistart_capacity;
        c.solutions_found = from.solutions_found;
        evaluate(c, result.flux_map.S * nominal.V * c.K);
        c.feasible = c.residual <= eq27_tolerance;
        c.origin = "symmetry image of case " + std::to_string(from_index);
        return c.feasible;
    }
};

// Pole permutations of a single ring circuit (rotations, reflections) that
// leave V, the span of the D_j, the pole areas and the iron uniform, with one
// coil per pole. Anything else: only the identity.
std::vector<std::vector<int>> symmetries(const model::MagneticModel& model, const NominalModel& nominal) {
    const auto& a = model.actuator;
    const std::size_t n = a.poles.size();
    std::vector<int> identity(n);
    for (std::size_t i = 0; i < n; ++i) identity[i] = static_cast<int>(i);
    std::vector<std::vector<int>> group{identity};
    if (a.circuits.size() != 1 || a.circuits[0].poles.size() != n || n < 3) return group;
    if (a.coils.sets.size() != n) return group;
    for (std::size_t s = 0; s < n; ++s)
        if (a.coils.sets[s].members.size() != 1 || a.coils.sets[s].members[0].pole != static_cast<int>(s)) return group;
    auto uniform = [](const std::vector<GiNaC::ex>& values) {
        for (const auto& v : values)
            if (!(v - values.front()).is_zero()) return false;
        return true;
    };
    std::vector<GiNaC::ex> areas;
    for (const auto& pole : a.poles) areas.push_back(pole.area);
    if (!uniform(areas)) return group;
    const auto& circuit = a.circuits[0];
    if (circuit.back_iron && !uniform(circuit.back_iron->areas)) return group;
    if (circuit.journal && !uniform(circuit.journal->areas)) return group;

    const auto N = static_cast<Index>(n);
    MatrixXd D(N, static_cast<Index>(model.dof_count));
    for (std::size_t k = 0; k < model.dof_count; ++k) D.col(static_cast<Index>(k)) = nominal.energy_gradient[k];
    const auto& order = circuit.poles;  // stator order
    for (int reflect = 0; reflect < 2; ++reflect)
        for (std::size_t shift = 0; shift < n; ++shift) {
            if (!reflect && shift == 0) continue;
            std::vector<int> perm(n);
            for (std::size_t t = 0; t < n; ++t) {
                const std::size_t image = reflect ? (shift + n - t) % n : (t + shift) % n;
                perm[static_cast<std::size_t>(order[t])] = order[image];
            }
            MatrixXd PV(N, N), PD(N, D.cols());
            for (Index i = 0; i < N; ++i) {
                PD.row(perm[static_cast<std::size_t>(i)]) = D.row(i);
                for (Index j = 0; j < N; ++j) PV(perm[static_cast<std::size_t>(i)], perm[static_cast<std::size_t>(j)]) = nominal.V(i, j);
            }
            if ((PV - nominal.V).norm() > 1e-12 * nominal.V.norm()) continue;
            const MatrixXd R = D.completeOrthogonalDecomposition().solve(PD);
            if ((D * R - PD).norm() > 1e-12 * D.norm()) continue;
            group.push_back(perm);
        }
    return group;
}

class Progress {
public:
    Progress(bool enabled, std::size_t total) : enabled_(enabled && isatty(STDERR_FILENO) != 0), total_(total) {}
    void step() {
        if (!enabled_) return;
        std::lock_guard<std::mutex> lock(mutex_);
        ++done_;
        const std::size_t width = 40, filled = total_ ? width * done_ / total_ : width;
        std::string bar(filled, '#');
        bar += std::string(width - filled, ' ');
        std::fprintf(stderr, "\rlinearizing failure cases [%s] %zu/%zu", bar.c_str(), done_, total_);
        if (done_ == total_) std::fprintf(stderr, "\n");
        std::fflush(stderr);
    }

private:
    bool enabled_;
    std::size_t total_, done_ = 0;
    std::mutex mutex_;
};

}  // namespace

LinearizationResult solve_linearization(const model::MagneticModel& model, const NominalModel& nominal, bool progress) {
    const auto& a = model.actuator;
    const ir::Linearization& spec = *a.linearization;
    LinearizationResult result;
    result.all_faults = spec.all_faults;
    if (a.iron.saturation) result.saturation = to_double(*a.iron.saturation);
    result.flux_map = stator_flux_map(a);
    result.flux_map_without_back_iron = stator_flux_map(a, false, true);
    for (std::size_t k = 0; k < model.dof_count; ++k)
        if (a.dofs[k].kind == ir::DofKind::translation) result.capacity_dofs.push_back(static_cast<int>(k));
    if (result.capacity_dofs.empty())
        for (std::size_t k = 0; k < model.dof_count; ++k) result.capacity_dofs.push_back(static_cast<int>(k));

    // Sets failed in the base case, then each case's further failures.
    const std::size_t set_count = a.coils.sets.size();
    std::vector<bool> base_failed(set_count, false);
    for (std::size_t s = 0; s < set_count; ++s)
        for (const auto& member : a.coils.sets[s].members)
            if (std::find(a.coils.failed_poles.begin(), a.coils.failed_poles.end(), member.pole) !=
                a.coils.failed_poles.end())
                base_failed[s] = true;
    auto sets_of = [&](const std::vector<int>& extra_poles) {
        std::vector<int> sets;
        for (std::size_t s = 0; s < set_count; ++s) {
            bool failed = base_failed[s];
            for (const auto& member : a.coils.sets[s].members)
                if (std::find(extra_poles.begin(), extra_poles.end(), member.pole) != extra_poles.end()) failed = true;
            if (failed) sets.push_back(static_cast<int>(s));
        }
        return sets;
    };

    std::vector<std::vector<int>> case_sets{sets_of({})};
    std::vector<int> listed{-1};
    auto add_case = [&](std::vector<int> sets, int is_listed) {
        for (std::size_t k = 0; k < case_sets.size(); ++k)
            if (case_sets[k] == sets) {
                if (is_listed >= 0 && listed[k] < 0) listed[k] = is_listed;
                return;
            }
        case_sets.push_back(std::move(sets));
        listed.push_back(is_listed);
    };
    if (spec.all_faults) {
        std::vector<int> alive;
        for (std::size_t s = 0; s < set_count; ++s)
            if (!base_failed[s]) alive.push_back(static_cast<int>(s));
        std::vector<std::uint64_t> masks;
        for (std::uint64_t mask = 1; mask < (std::uint64_t{1} << alive.size()); ++mask) masks.push_back(mask);
        std::stable_sort(masks.begin(), masks.end(), [](std::uint64_t x, std::uint64_t y) {
            return __builtin_popcountll(x) < __builtin_popcountll(y);
        });
        for (auto mask : masks) {
            std::vector<int> sets;
            for (std::size_t s = 0; s < set_count; ++s) {
                const auto it = std::find(alive.begin(), alive.end(), static_cast<int>(s));
                const bool extra = it != alive.end() && (mask >> (it - alive.begin()) & 1u);
                if (base_failed[s] || extra) sets.push_back(static_cast<int>(s));
            }
            add_case(std::move(sets), -1);
        }
    }
    for (std::size_t k = 0; k < spec.faults.size(); ++k) add_case(sets_of(spec.faults[k]), static_cast<int>(k));

    // GiNaC work (K per case) stays on this thread.
    result.cases.resize(case_sets.size());
    for (std::size_t k = 0; k < case_sets.size(); ++k) {
        auto& c = result.cases[k];
        c.failed_sets = case_sets[k];
        c.failed_poles = failed_poles_of(a, c.failed_sets);
        for (std::size_t j = 0; j < a.poles.size(); ++j)
            if (!std::binary_search(c.failed_poles.begin(), c.failed_poles.end(), static_cast<int>(j)))
                c.alive_poles.push_back(static_cast<int>(j));
        c.listed = listed[k];
        c.K = k == 0 ? nominal.K : case_K(a, c.failed_sets);
    }

    // Ψ and its Jacobian for each coil count that occurs (GiNaC: this thread).
    std::map<Index, LinearizationProgram> programs;
    const MatrixXd healthy_K = result.cases[0].failed_sets.empty() ? MatrixXd() : case_K(a, {});
    auto add_program = [&](Index m) {
        if (m > 0 && !programs.count(m))
            programs.emplace(m, LinearizationProgram(static_cast<std::size_t>(m), model.dof_count));
    };
    for (const auto& c : result.cases) add_program(c.K.cols());
    add_program(healthy_K.cols());

    Solver solver{model, nominal, result, spec, programs};
    const unsigned threads = std::min<unsigned>(2, std::max<unsigned>(1, std::thread::hardware_concurrency()));
    // With coils already failed in the spec, the healthy stator's solution is
    // the natural source of an exact transfer (eq 49-50, §5.1): solve it too.
    std::vector<MatrixXd> from_healthy;
    if (!result.cases[0].failed_sets.empty()) {
        CaseSolution healthy;
        healthy.K = healthy_K;
        solver.solve(healthy, {}, threads);
        if (healthy.feasible) from_healthy.push_back(healthy.K * healthy.W);
    }
    solver.solve(result.cases[0], from_healthy, threads);
    result.solved_classes = 1;
    std::vector<MatrixXd> from_base = from_healthy;
    if (result.cases[0].feasible) from_base.push_back(result.cases[0].K * result.cases[0].W);

    // Symmetry classes of the remaining cases: the representative is the first
    // case of its orbit in case order; the base case is its own class.
    const auto group = symmetries(model, nominal);
    result.symmetry_order = static_cast<int>(group.size());
    std::map<std::vector<int>, std::size_t> index_of;
    for (std::size_t k = 0; k < case_sets.size(); ++k) index_of[case_sets[k]] = k;
    std::vector<std::size_t> representative(case_sets.size());
    std::vector<std::size_t> perm_used(case_sets.size(), 0);
    for (std::size_t k = 0; k < case_sets.size(); ++k) representative[k] = k;
    for (std::size_t k = 1; k < case_sets.size(); ++k) {
        for (std::size_t g = 1; g < group.size(); ++g) {
            // The case whose failed sets map onto this one's under group[g].
            std::vector<int> image;
            for (int s : case_sets[k]) image.push_back(group[g][static_cast<std::size_t>(s)]);
            std::sort(image.begin(), image.end());
            const auto it = index_of.find(image);
            if (it == index_of.end() || it->second == 0 || it->second >= k) continue;
            if (representative[it->second] != it->second) continue;
            // case k = group[g](case it->second)? image above is g(case k); use the inverse map.
            representative[k] = it->second;
            perm_used[k] = g;
            break;
        }
    }
    std::vector<std::size_t> to_solve;
    for (std::size_t k = 1; k < case_sets.size(); ++k)
        if (representative[k] == k) to_solve.push_back(k);
    result.solved_classes += static_cast<int>(to_solve.size());

    // A few cases: one at a time, each sharing out its maximisations; many
    // cases: one per thread, which balances better.
    Progress bar(progress && case_sets.size() > 8, to_solve.size());
    const bool case_parallel = to_solve.size() >= 2 * threads;
    std::atomic<std::size_t> next{0};
    auto worker = [&] {
        for (std::size_t t = next++; t < to_solve.size(); t = next++) {
            solver.solve(result.cases[to_solve[t]], from_base, case_parallel ? 1 : threads);
            bar.step();
        }
    };
    std::vector<std::thread> pool;
    for (unsigned t = 1; case_parallel && t < threads; ++t) pool.emplace_back(worker);
    worker();
    for (auto& t : pool) t.join();

    // Images: group[g] maps case k onto its representative r, so the inverse
    // permutation maps r's pole currents onto case k's.
    for (std::size_t k = 1; k < case_sets.size(); ++k) {
        if (representative[k] == k) continue;
        const auto& g = group[perm_used[k]];
        std::vector<int> inverse(g.size());
        for (std::size_t i = 0; i < g.size(); ++i) inverse[static_cast<std::size_t>(g[i])] = static_cast<int>(i);
        auto& c = result.cases[k];
        if (!solver.solve_by_image(c, result.cases[representative[k]], inverse, static_cast<int>(representative[k]))) {
            solver.solve(c, from_base, threads);
            ++result.solved_classes;
        }
    }
    return result;
}

}  // namespace ambc::solve

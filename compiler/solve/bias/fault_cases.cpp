#include "solve/bias/fault_cases.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <optional>

#include "model/coil_basis.hpp"
#include "solve/bias/bias_linearization.hpp"
#include "solve/bias/capacity_optimiser.hpp"
#include "solve/bias/case_evaluation.hpp"
#include "solve/bias/stator_symmetry.hpp"
#include "solve/parallel.hpp"

namespace ambc::solve {

namespace {

using Eigen::Index;
using Eigen::MatrixXd;

// What one case needs that only the (single-threaded) GiNaC side can build.
struct CaseSetup {
    std::vector<int> failed_sets;
    MatrixXd K;
};

// A solved case's pole currents (n x (p+1)), offered to another case as a start.
struct Inherited {
    MatrixXd pole_currents;
    std::string origin;
};

// "the case with coils 7, 8 failed", or the case with none.
std::string case_name(const ir::Actuator& a, const std::vector<int>& failed_poles) {
    if (failed_poles.empty()) return "the case with every coil alive";
    std::string text;
    for (int p : failed_poles) text += (text.empty() ? "" : ", ") + std::to_string(a.poles[static_cast<std::size_t>(p)].number);
    return "the case with the coils of poles " + text + " failed";
}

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
    // The spec's fixed c0, evaluated here once: GiNaC's evaluation sets the
    // global GiNaC::Digits, so it must not run in the worker threads.
    std::optional<double> fixed_bias;

    [[nodiscard]] LinearizationSystem system_for(const MatrixXd& K) const {
        return {programs.at(K.cols()), nominal.force_matrices(K)};
    }

    [[nodiscard]] std::string dof_name(std::size_t j) const { return model.actuator.dofs[j].name; }

    // Fills bias, capacities, limiting element, polar curve for a verified W.
    void evaluate(CaseSolution& c, const MatrixXd& Vs) const {
        evaluate_case(c, {model, nominal, result, fixed_bias}, Vs, system_for(c.K));
    }

    // Accepts W only if eq 27 holds (polishing with a few eq 72 steps if rounding drifted).
    std::optional<MatrixXd> verified(const LinearizationSystem& system, MatrixXd W) const {
        if (eq27_residual(system.X(), W) <= eq27_tolerance * 1e-2) return W;
        auto polished = newton_solve(system, std::move(W), 20);
        if (polished.converged) return polished.W;
        return std::nullopt;
    }

    // inherited: solutions of other cases (the best of every case with one
    // more failed coil, valid here as they stand; the healthy stator's).
    // threads: how many may share this case's maximisations (1 when cases run in parallel).
    void solve(CaseSolution& c, const std::vector<Inherited>& inherited, unsigned threads) const {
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
        const std::uint64_t seed = case_seed(spec.seed, c.failed_sets);
        std::vector<CapacityStart> starts;
        const std::vector<MatrixXd> random = multistart(system, spec.starts, seed);
        c.solutions_found = static_cast<int>(random.size());
        double best_random = std::numeric_limits<double>::infinity();
        for (const auto& W : random) {
            best_random = std::min(best_random,
                                   worst_direction_capacity(Vs, W, result.capacity_dofs, std::nullopt).peak_per_unit_force);
            starts.push_back({W, "multistart"});
        }
        if (!random.empty()) c.multistart_capacity = std::pow(*result.saturation / best_random, 2);
        for (auto& W : polarity_starts(system, nominal.V * c.K, nominal.energy_gradient, spec.starts, seed))
            starts.push_back({std::move(W), "polarity-pattern start"});
        for (const auto& from : inherited) {
            const auto transferred = exact_transfer(nominal.V, c.K, from.pole_currents);
            if (!transferred) continue;  // eq 49 has no solution: this case lost flux patterns
            if (auto v = verified(system, *transferred)) starts.push_back({std::move(*v), from.origin});
        }
        if (starts.empty()) {
            const auto count = eq27_count(static_cast<std::size_t>(m), p);
            c.reason = "no W satisfies eq 27 to 1e-10 from " + std::to_string(spec.starts) + " starts of eq 69-73";
            if (count.constraints > count.unknowns)
                c.reason += "; eq 27 has " + std::to_string(count.constraints) + " constraints for " +
                            std::to_string(count.unknowns) + " unknowns after removing the scaling freedom of zeta";
            return;
        }
        const CapacitySearch search = maximise_load_capacity(system, Vs, std::move(starts), result.capacity_dofs, threads);
        if (search.distinct_starts == 0) {
            c.reason = "no solution of eq 27 found from " + std::to_string(spec.starts) +
                       " starts of eq 69-73 stays within eq 27's tolerance at its best zeta (eq 46)";
            return;
        }
        c.origin = search.origin;
        c.certificate.distinct_starts = search.distinct_starts;
        c.certificate.polished = search.polished;
        c.certificate.distinct_maxima = search.distinct_maxima;
        c.certificate.reaching_best = search.reaching_best;
        c.W = search.W;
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

    // Takes `from`'s flux pattern into case c (eq 49-50) if it transfers
    // exactly, satisfies eq 27 and gives c more capacity than it has.
    void adopt_transfer(CaseSolution& c, const CaseSolution& from, const std::string& origin) const {
        if (!from.feasible || !from.load_capacity || c.K.cols() == 0) return;
        if (c.feasible && c.load_capacity && *c.load_capacity >= *from.load_capacity * (1 - 1e-12)) return;
        const auto W = exact_transfer(nominal.V, c.K, from.K * from.W);
        if (!W) return;
        const LinearizationSystem system = system_for(c.K);
        const auto normalised = normalise_force_columns(system.X(), *W);
        if (!normalised) return;
        auto v = verified(system, *normalised);
        if (!v) return;
        CaseSolution trial = c;
        trial.W = *v;
        evaluate(trial, result.flux_map.S * nominal.V * trial.K);
        if (!(trial.residual <= eq27_tolerance) || !trial.load_capacity) return;
        if (c.feasible && c.load_capacity && !(*trial.load_capacity > *c.load_capacity)) return;
        trial.feasible = true;
        trial.reason.clear();
        trial.origin = origin;
        c = std::move(trial);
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
        c.certificate = from.certificate;
        evaluate(c, result.flux_map.S * nominal.V * c.K);
        c.feasible = c.residual <= eq27_tolerance;
        c.origin = "symmetry image of case " + std::to_string(from_index);
        return c.feasible;
    }
};

// Counts the solved cases for the caller's Progress (any thread).
class CaseCounter {
public:
    CaseCounter(Progress* progress, std::size_t total) : progress_(progress), total_(total) {}
    void step() {
        if (!progress_) return;
        std::lock_guard<std::mutex> lock(mutex_);
        progress_->advance(++done_, total_);
    }

private:
    Progress* progress_;
    std::size_t total_, done_ = 0;
    std::mutex mutex_;
};

}  // namespace

LinearizationResult solve_linearization(const model::MagneticModel& model, const NominalModel& nominal, Progress* progress) {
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
    if (result.saturation)
        result.pole_flux_bound = pole_flux_bound(nominal.energy_gradient, result.capacity_dofs, *result.saturation);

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

    Solver solver{model, nominal, result, spec, programs,
                  spec.bias ? std::optional<double>(to_double(*spec.bias)) : std::nullopt};
    const unsigned threads = solver_threads();
    // With coils already failed in the spec, the healthy stator's solution is
    // the natural source of an exact transfer (eq 49-50, §5.1): solve it too.
    std::vector<Inherited> from_healthy;
    if (!result.cases[0].failed_sets.empty()) {
        CaseSolution healthy;
        healthy.K = healthy_K;
        solver.solve(healthy, {}, threads);
        if (healthy.feasible)
            from_healthy.push_back({healthy.K * healthy.W, "exact transfer (eq 49-50) from the stator with every coil alive"});
    }

    // The fault lattice: a W with a coil dead is also a W with that coil
    // alive, so no case may report less than a case with more failed coils.
    // Cases are solved from the most failed coils to the fewest, each also
    // starting from the best W of every case with one more failed coil.
    const std::size_t count = case_sets.size();
    std::map<std::vector<int>, std::size_t> index_of;
    for (std::size_t k = 0; k < count; ++k) index_of[case_sets[k]] = k;
    // children[k]: the bank's cases whose failed sets are the smallest strict
    // supersets of k's; under `faults: all`, those with one more failed set.
    std::vector<std::vector<std::size_t>> children(count), parents(count);
    auto link = [&](std::size_t k, std::size_t d) {
        children[k].push_back(d);
        parents[d].push_back(k);
    };
    for (std::size_t k = 0; k < count; ++k) {
        if (spec.all_faults) {
            for (std::size_t s = 0; s < set_count; ++s) {
                if (std::binary_search(case_sets[k].begin(), case_sets[k].end(), static_cast<int>(s))) continue;
                std::vector<int> more = case_sets[k];
                more.insert(std::upper_bound(more.begin(), more.end(), static_cast<int>(s)), static_cast<int>(s));
                if (const auto it = index_of.find(more); it != index_of.end()) link(k, it->second);
            }
            continue;
        }
        auto contains = [&](std::size_t outer, std::size_t inner) {
            return case_sets[outer].size() > case_sets[inner].size() &&
                   std::includes(case_sets[outer].begin(), case_sets[outer].end(), case_sets[inner].begin(),
                                 case_sets[inner].end());
        };
        for (std::size_t d = 0; d < count; ++d) {
            if (!contains(d, k)) continue;
            bool minimal = true;
            for (std::size_t e = 0; e < count && minimal; ++e) minimal = !(contains(d, e) && contains(e, k));
            if (minimal) link(k, d);
        }
    }
    auto inherited_for = [&](std::size_t k) {
        std::vector<Inherited> out = from_healthy;
        for (std::size_t d : children[k]) {
            const auto& child = result.cases[d];
            if (child.feasible)
                out.push_back({child.K * child.W, "the best W of " + case_name(a, child.failed_poles) + " (valid as it stands)"});
        }
        return out;
    };

    // Symmetry classes: the representative is the first case of its orbit in
    // case order; an orbit's cases all have the same number of failed coils.
    const auto group = stator_symmetries(model, nominal);
    result.symmetry_order = static_cast<int>(group.size());
    std::vector<std::size_t> representative(count);
    std::vector<std::size_t> perm_used(count, 0);
    for (std::size_t k = 0; k < count; ++k) representative[k] = k;
    for (std::size_t k = 1; k < count; ++k) {
        for (std::size_t g = 1; g < group.size(); ++g) {
            std::vector<int> image;  // the failed sets of g(case k)
            for (int s : case_sets[k]) image.push_back(group[g][static_cast<std::size_t>(s)]);
            std::sort(image.begin(), image.end());
            const auto it = index_of.find(image);
            if (it == index_of.end() || it->second == 0 || it->second >= k) continue;
            if (representative[it->second] != it->second) continue;
            representative[k] = it->second;
            perm_used[k] = g;
            break;
        }
    }
    std::size_t to_solve_total = 0;
    for (std::size_t k = 0; k < count; ++k) to_solve_total += representative[k] == k;
    CaseCounter bar(progress, to_solve_total);

    std::map<std::size_t, std::vector<std::size_t>, std::greater<>> levels;  // failed sets -> cases, most first
    for (std::size_t k = 0; k < count; ++k) levels[case_sets[k].size()].push_back(k);
    for (const auto& [failures, members] : levels) {
        std::vector<std::size_t> to_solve;
        for (std::size_t k : members)
            if (representative[k] == k) to_solve.push_back(k);
        result.solved_classes += static_cast<int>(to_solve.size());
        // A few cases: one at a time, each sharing out its polishes; many:
        // one per thread, which balances better.
        const bool case_parallel = to_solve.size() >= 2 * threads;
        in_parallel(to_solve.size(), case_parallel ? threads : 1, [&](std::size_t t) {
            solver.solve(result.cases[to_solve[t]], inherited_for(to_solve[t]), case_parallel ? 1 : threads);
            bar.step();
        });
        // Images: group[g] maps case k onto its representative r, so the
        // inverse permutation maps r's pole currents onto case k's.
        for (std::size_t k : members) {
            if (representative[k] == k) continue;
            const auto& g = group[perm_used[k]];
            std::vector<int> inverse(g.size());
            for (std::size_t i = 0; i < g.size(); ++i) inverse[static_cast<std::size_t>(g[i])] = static_cast<int>(i);
            auto& c = result.cases[k];
            if (!solver.solve_by_image(c, result.cases[representative[k]], inverse, static_cast<int>(representative[k]))) {
                solver.solve(c, inherited_for(k), threads);
                ++result.solved_classes;
            }
        }
    }

    // Downwards: a case with one fewer failed coil may hand its flux pattern
    // over exactly (eq 49-50) when V's null space absorbs the loss (§5.1: one
    // failed coil of a stator with a coil on every pole costs nothing).
    for (auto level = levels.rbegin(); level != levels.rend(); ++level)
        for (std::size_t k : level->second)
            for (std::size_t r : parents[k])
                solver.adopt_transfer(result.cases[k], result.cases[r],
                                      "exact transfer (eq 49-50) from " + case_name(a, result.cases[r].failed_poles));
    // Upwards again, so that every case has at least the capacity of every
    // case with more failed coils, whatever the downward pass changed.
    for (const auto& [failures, members] : levels)
        for (std::size_t k : members)
            for (std::size_t d : children[k])
                solver.adopt_transfer(result.cases[k], result.cases[d],
                                      "the best W of " + case_name(a, result.cases[d].failed_poles) + " (valid as it stands)");
    return result;
}

}  // namespace ambc::solve

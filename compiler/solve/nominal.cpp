#include "solve/nominal.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

#include "ir/constant_value.hpp"
#include "ir/physical_constants.hpp"
#include "model/pole_path.hpp"

namespace ambc::solve {

namespace {

using GiNaC::ex;

// to_double() with a memory: a model's per-pole numbers repeat (a ring's
// gradients are ±cos θ of a few angles, K's columns hold two values each), and
// every 30-digit evalf of a sqrt(2) or a cos(π/8) costs as much as the rest of
// the nominal evaluation. The values are to_double's, so nothing changes.
class Evaluator {
public:
    explicit Evaluator(const GiNaC::exmap& at) : at_(at) {}

    double operator()(const ex& exact) {
        if (GiNaC::is_exactly_a<GiNaC::numeric>(exact)) return solve::to_double(exact);
        const auto [it, inserted] = values_.try_emplace(exact, 0.0);
        if (inserted) it->second = solve::to_double(exact.subs(at_, GiNaC::subs_options::no_pattern));
        return it->second;
    }

    Eigen::VectorXd operator()(const std::vector<ex>& exact) {
        Eigen::VectorXd v(static_cast<Eigen::Index>(exact.size()));
        for (std::size_t i = 0; i < exact.size(); ++i) v(static_cast<Eigen::Index>(i)) = (*this)(exact[i]);
        return v;
    }

    Eigen::MatrixXd operator()(const GiNaC::matrix& exact) {
        Eigen::MatrixXd m(exact.rows(), exact.cols());
        for (unsigned r = 0; r < exact.rows(); ++r)
            for (unsigned c = 0; c < exact.cols(); ++c) m(r, c) = (*this)(exact(r, c));
        return m;
    }

private:
    const GiNaC::exmap& at_;
    std::map<ex, double, GiNaC::ex_is_less> values_;
};

// Products of correctly rounded factors leave round-off (~1e-20) where the
// exact entry is zero; that noise would print as data. Entries this far below
// the matrix's largest carry no physical meaning.
void clear_roundoff(Eigen::MatrixXd& m) {
    const double scale = m.cwiseAbs().maxCoeff();
    for (Eigen::Index i = 0; i < m.size(); ++i)
        if (std::abs(m.data()[i]) <= 1e-13 * scale) m.data()[i] = 0.0;
}

}  // namespace

double to_double(const GiNaC::ex& exact) {
    const auto fail = [&]() -> double {
        std::ostringstream s;
        s << exact;
        throw std::logic_error("not a real number after substitution: " + s.str());
    };
    GiNaC::numeric value;
    try {
        value = ir::working_value(exact);  // the front end's rule (ir/constant_value.hpp)
    } catch (const std::logic_error&) {
        return fail();
    }
    if (!value.is_real()) return fail();
    return value.to_double();
}

Eigen::MatrixXd to_double(const GiNaC::matrix& exact, const GiNaC::exmap& at) {
    Eigen::MatrixXd m(exact.rows(), exact.cols());
    for (unsigned r = 0; r < exact.rows(); ++r)
        for (unsigned c = 0; c < exact.cols(); ++c) m(r, c) = to_double(exact(r, c).subs(at));
    return m;
}

NominalModel evaluate_nominal(const model::MagneticModel& model) {
    // Numbers only: the per-pole values (gaps, their first and second position
    // derivatives, areas, turns) are evaluated exactly once each, and V, its
    // position derivatives and the X_j follow from the closed form of the
    // circuit in double arithmetic. Evaluating the n^2 symbolic entries of
    // V(q) instead costs O(n^3) symbolic work: 2 s at 32 poles against
    // milliseconds this way.
    NominalModel nominal;
    const auto& at = model.nominal;
    const auto& actuator = model.actuator;
    const auto n = static_cast<Eigen::Index>(model.pole_count);
    const auto p = model.dof_count;
    const double mu0 = ir::mu0_value;
    Evaluator value(at);

    nominal.gaps = value(model.gaps);
    Eigen::VectorXd area(n), turns(n);
    for (Eigen::Index j = 0; j < n; ++j) {
        area(j) = value(actuator.poles[static_cast<std::size_t>(j)].area);
        turns(j) = value(actuator.poles[static_cast<std::size_t>(j)].turns);
    }
    std::vector<Eigen::VectorXd> dg(p);                                        // dg/dq_k
    std::vector<std::vector<Eigen::VectorXd>> ddg(p, std::vector<Eigen::VectorXd>(p));  // d2g/dq_j dq_k
    for (std::size_t k = 0; k < p; ++k) {
        dg[k] = value(model.gap_gradient[k]);
        const auto& qk = GiNaC::ex_to<GiNaC::symbol>(model.position[k]);
        for (std::size_t j = 0; j < p; ++j) {
            std::vector<ex> second;
            for (const auto& e : model.gap_gradient[j]) second.push_back(model::derivative(e, qk));
            ddg[j][k] = value(second);
        }
    }
    nominal.K = value(model.coils.K);

    // B_j = mu0 P_j/A_j (N_j I_j - u), u = sum P_k N_k I_k / S, S = sum P_k
    // (see model/magnetic_model.hpp), and its derivative along dq_k. Each
    // pole's path enters as its permeance P_k, its derivative along q, and
    // "unit" = A_j/P_j, the divisor of mu0 in B_j (model/pole_path.hpp); the
    // ideal circuit's P_k = A_k/g_k and unit g_j are computed as before.
    const Eigen::VectorXd& g = nominal.gaps;
    const bool ideal = model::ideal_pole_paths(actuator);
    Eigen::VectorXd permeance(n), unit(n);
    std::vector<Eigen::VectorXd> dpermeance(p, Eigen::VectorXd(n)), dinverse_unit(p, Eigen::VectorXd(n));
    // d rho_gap/dg and d2 rho_gap/dg2 per pole (only for a non-ideal path)
    Eigen::VectorXd rho1 = Eigen::VectorXd::Zero(n), rho2 = Eigen::VectorXd::Zero(n);
    if (ideal) {
        for (Eigen::Index k = 0; k < n; ++k) {
            permeance(k) = area(k) / g(k);
            unit(k) = g(k);
            for (std::size_t l = 0; l < p; ++l) {
                dpermeance[l](k) = -(area(k) * dg[l](k) / (g(k) * g(k)));
                dinverse_unit[l](k) = -dg[l](k) / (g(k) * g(k));
            }
        }
    } else {
        const GiNaC::realsymbol gap("g");
        for (Eigen::Index k = 0; k < n; ++k) {
            const auto uk = static_cast<std::size_t>(k);
            const ex P = model::pole_permeance(actuator, uk, gap);
            const ex rho = model::gap_reluctance(actuator, uk, gap);
            const GiNaC::exmap at_gap{{gap, model.gaps[uk].subs(at, GiNaC::subs_options::no_pattern)}};  // exact
            const auto at = [&](const ex& e) { return solve::to_double(e.subs(at_gap)); };
            permeance(k) = at(P);
            const double dP = at(P.diff(gap));
            rho1(k) = at(rho.diff(gap));
            rho2(k) = at(rho.diff(gap, 2));
            unit(k) = area(k) / permeance(k);
            for (std::size_t l = 0; l < p; ++l) {
                dpermeance[l](k) = dP * dg[l](k);
                dinverse_unit[l](k) = dpermeance[l](k) / area(k);
            }
        }
    }
    nominal.V = Eigen::MatrixXd::Zero(n, n);
    std::vector<Eigen::MatrixXd> dV(p, Eigen::MatrixXd::Zero(n, n));
    for (const auto& circuit : actuator.circuits) {
        double s = 0;
        std::vector<double> ds(p, 0.0);
        for (int k : circuit.poles) {
            s += permeance(k);
            for (std::size_t l = 0; l < p; ++l) ds[l] += dpermeance[l](k);
        }
        for (int j : circuit.poles) {
            for (int k : circuit.poles) {
                const double pk = permeance(k);
                const double share = pk * turns(k) / s;
                const double own = (j == k ? turns(j) : 0.0) - share;
                nominal.V(j, k) = mu0 / unit(j) * own;
                for (std::size_t l = 0; l < p; ++l) {
                    const double dpk = dpermeance[l](k);
                    const double dshare = turns(k) * (dpk * s - pk * ds[l]) / (s * s);
                    dV[l](j, k) = mu0 * (dinverse_unit[l](j) * own - dshare / unit(j));
                }
            }
        }
    }

    // (D_k)_jj: A_j/(2 mu0) dg_j/dq_k, or A_j^2/(2 mu0) d(rho_gap,j)/dq_k (model/magnetic_model.cpp)
    const Eigen::ArrayXd area_squared = area.array() * area.array();
    const auto energy_diagonal_gradient = [&](const Eigen::VectorXd& dgk) -> Eigen::VectorXd {
        if (ideal) return (dgk.array() * area.array() / (2 * mu0)).matrix();
        return (area_squared * rho1.array() * dgk.array() / (2 * mu0)).matrix();
    };
    const Eigen::MatrixXd vk = nominal.V * nominal.K;
    for (std::size_t j = 0; j < p; ++j) nominal.energy_gradient.push_back(energy_diagonal_gradient(dg[j]));  // D_j (eq 13)
    nominal.X = nominal.force_matrices(nominal.K);
    for (auto& x : nominal.X) clear_roundoff(x);
    for (std::size_t j = 0; j < p; ++j) {
        const Eigen::VectorXd& d = nominal.energy_gradient[j];
        std::vector<Eigen::MatrixXd> derivatives;
        for (std::size_t k = 0; k < p; ++k) {
            Eigen::VectorXd dd;
            if (ideal)
                dd = (ddg[j][k].array() * area.array() / (2 * mu0)).matrix();
            else
                dd = (area_squared * (rho2.array() * dg[j].array() * dg[k].array() + rho1.array() * ddg[j][k].array()) /
                      (2 * mu0))
                         .matrix();
            const Eigen::MatrixXd dvk = dV[k] * nominal.K;
            const Eigen::MatrixXd half = dvk.transpose() * d.asDiagonal() * vk;
            Eigen::MatrixXd dx = -(half + half.transpose() + vk.transpose() * dd.asDiagonal() * vk);
            clear_roundoff(dx);
            derivatives.push_back(dx);
        }
        nominal.dX.push_back(std::move(derivatives));
    }
    return nominal;
}

std::vector<Eigen::MatrixXd> NominalModel::force_matrices(const Eigen::MatrixXd& M) const {
    const Eigen::MatrixXd vm = V * M;
    std::vector<Eigen::MatrixXd> X;
    for (const auto& d : energy_gradient) X.push_back(-(vm.transpose() * d.asDiagonal() * vm));
    return X;
}

Eigen::MatrixXd coil_currents_matrix(const model::MagneticModel& model, const NominalModel& nominal) {
    const auto& sets = model.actuator.coils.sets;
    const auto m = nominal.K.cols(), coils = static_cast<Eigen::Index>(sets.size());
    Eigen::MatrixXd k_coils = Eigen::MatrixXd::Zero(coils, m);
    const Eigen::MatrixXd wiring = model::set_to_pole(model.actuator);
    for (Eigen::Index s = 0; s < coils; ++s) {
        const auto& members = sets[static_cast<std::size_t>(s)].members;
        // Every pole of a coil carries its current with the pole's sign; a failed
        // coil's poles have zero rows in K.
        const auto& first = members.front();
        k_coils.row(s) = first.sign * nominal.K.row(first.pole);
    }
    const double tolerance = 1e-12 * std::max(1.0, nominal.K.cwiseAbs().maxCoeff());
    if ((wiring * k_coils - nominal.K).cwiseAbs().maxCoeff() > tolerance)
        throw std::logic_error("K is not the wiring times K_coils: a coil's poles carry different currents");
    if ((k_coils.transpose() * k_coils - Eigen::MatrixXd::Identity(m, m)).cwiseAbs().maxCoeff() > 1e-12)
        throw std::logic_error("K_coils' columns are not orthonormal");
    return k_coils;
}

}  // namespace ambc::solve

#include "solve/dynamics/electrical.hpp"

#include <cmath>
#include <vector>

#include "ir/constant_value.hpp"
#include "solve/nominal.hpp"

namespace ambc::solve {

namespace {

using GiNaC::ex;

// An entry of E, K_i or K_x at the operating point: its working-precision
// value (to_double), except that an exact zero the symbols do not show (the
// cross stiffness of a symmetric ring is a sum of terms in cos(22.5 deg) that
// cancel) is 0. Evaluated at 30 digits such a zero leaves round-off of about
// 1e-30 of its terms, whose digits depended on the order GiNaC added them in,
// an order of hashes that changes from run to run: the Kx of one spec differed
// in every run (issue 24). The rule (for L too): an entry whose value shrinks by ten orders
// or more when evaluated again at twice the precision is round-off of zero, and
// is 0. A genuine value keeps its leading digits at both precisions.
double number(const ex& e, const GiNaC::exmap& at) {
    const ex value = e.subs(at);
    const double working = to_double(value);
    if (working == 0.0) return 0.0;
    double twice = 0.0;
    {
        const ir::DigitsGuard digits(2 * ir::working_digits);
        const ex evaluated = GiNaC::evalf(value);
        if (!GiNaC::is_a<GiNaC::numeric>(evaluated)) return working;
        twice = GiNaC::ex_to<GiNaC::numeric>(evaluated).real().to_double();
    }
    return std::abs(twice) <= 1e-10 * std::abs(working) ? 0.0 : working;
}

}  // namespace

ElectricalNumbers evaluate_electrical(const model::MagneticModel& model, const model::ElectricalModel& el) {
    ElectricalNumbers e;
    const auto ms = static_cast<Eigen::Index>(el.circuit_currents.size());
    const auto p = model.dof_count;
    const GiNaC::exmap& at = el.operating_point;

    e.bias.resize(ms);
    for (Eigen::Index c = 0; c < ms; ++c) e.bias(c) = number(el.circuit_currents[static_cast<std::size_t>(c)], at);
    e.L.resize(ms, ms);
    for (Eigen::Index r = 0; r < ms; ++r)
        for (Eigen::Index c = 0; c < ms; ++c)
            e.L(r, c) = number(el.inductance_exact(static_cast<unsigned>(r), static_cast<unsigned>(c)), {});
    e.L = (0.5 * (e.L + e.L.transpose())).eval();  // symmetric exactly; this only removes last-bit noise
    e.R = Eigen::MatrixXd::Zero(ms, ms);
    for (Eigen::Index c = 0; c < ms; ++c) e.R(c, c) = to_double(el.circuit_resistance[static_cast<std::size_t>(c)]);

    e.E.resize(ms, static_cast<Eigen::Index>(p));
    e.Ki.resize(static_cast<Eigen::Index>(p), ms);
    e.Kx.resize(static_cast<Eigen::Index>(p), static_cast<Eigen::Index>(p));
    for (std::size_t k = 0; k < p; ++k) {
        const auto& qk = GiNaC::ex_to<GiNaC::symbol>(model.position[k]);
        const auto K = static_cast<Eigen::Index>(k);
        for (Eigen::Index c = 0; c < ms; ++c) {
            const auto& ic = el.circuit_currents[static_cast<std::size_t>(c)];
            e.E(c, K) = number(el.linkage[static_cast<std::size_t>(c)].diff(qk), at);
            e.Ki(K, c) = number(el.force[k].diff(ic), at);
        }
        for (std::size_t l = 0; l < p; ++l)
            e.Kx(K, static_cast<Eigen::Index>(l)) =
                0.0 - number(el.force[k].diff(GiNaC::ex_to<GiNaC::symbol>(model.position[l])), at);
    }

    // Î -> I_s: K = C T, and C's columns (disjoint ±1 patterns) are orthogonal.
    const Eigen::MatrixXd c_num = to_double(el.C, {});
    const Eigen::MatrixXd k_num = to_double(model.coils.K, {});
    e.circuits_from_independent = (c_num.transpose() * c_num).ldlt().solve(c_num.transpose() * k_num);
    e.Ki_independent = e.Ki * e.circuits_from_independent;

    // Null space of L: the zero-inductance modes (power paper eq 30).
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(e.L);
    e.inductance_eigenvalues = eig.eigenvalues();
    const double largest = ms ? e.inductance_eigenvalues.cwiseAbs().maxCoeff() : 0.0;
    std::vector<Eigen::Index> null_columns;
    for (Eigen::Index i = 0; i < e.inductance_eigenvalues.size(); ++i)
        if (std::abs(e.inductance_eigenvalues(i)) <= 1e-9 * largest) null_columns.push_back(i);
    e.null_space.resize(ms, static_cast<Eigen::Index>(null_columns.size()));
    for (std::size_t i = 0; i < null_columns.size(); ++i) {
        Eigen::VectorXd v = eig.eigenvectors().col(null_columns[i]);
        for (Eigen::Index r = 0; r < v.size(); ++r)  // deterministic sign: first nonzero entry positive
            if (std::abs(v(r)) > 1e-9) {
                if (v(r) < 0) v = -v;
                break;
            }
        e.null_space.col(static_cast<Eigen::Index>(i)) = v;
    }
    for (Eigen::Index i = 0; i < e.inductance_eigenvalues.size(); ++i)
        if (std::abs(e.inductance_eigenvalues(i)) <= 1e-9 * largest) e.inductance_eigenvalues(i) = 0.0;

    // The ring of power paper eq 33 adds l_p w w', w the ring turns of each
    // circuit (±1: the same turns, wound along or against). It fits a single
    // null vector whose entries all have one magnitude. l_p minimises the
    // off-diagonal part of L + l_p w w' (least squares); for the symmetric
    // n-pole that is eq 33's (1/n)(a μ0 N²/g0), and the result is eq 34.
    if (e.null_space.cols() == 1 && ms > 1) {
        const Eigen::VectorXd v = e.null_space.col(0);
        const double magnitude = v.cwiseAbs().maxCoeff();
        if ((v.cwiseAbs().array() - magnitude).abs().maxCoeff() <= 1e-9 * magnitude) {
            e.ring_applicable = true;
            e.ring_windings = v.unaryExpr([](double x) { return x < 0 ? -1.0 : 1.0; });
            double numerator = 0, denominator = 0;
            for (Eigen::Index r = 0; r < ms; ++r)
                for (Eigen::Index c = 0; c < ms; ++c)
                    if (r != c) {
                        const double ww = e.ring_windings(r) * e.ring_windings(c);
                        numerator -= e.L(r, c) * ww;
                        denominator += ww * ww;
                    }
            e.ring_inductance = numerator / denominator;
            e.L_with_ring = e.L + e.ring_inductance * e.ring_windings * e.ring_windings.transpose();
            double off = 0;
            for (Eigen::Index r = 0; r < ms; ++r)
                for (Eigen::Index c = 0; c < ms; ++c)
                    if (r != c) off = std::max(off, std::abs(e.L_with_ring(r, c)));
            e.ring_decouples = off <= 1e-9 * largest;
        }
    }
    return e;
}

}  // namespace ambc::solve

#include "solve/dynamics/controller_realisation.hpp"

#include <fmt/format.h>

#include <cmath>
#include <complex>

#include "solve/nominal.hpp"

namespace ambc::solve {

namespace {

using Eigen::Index;
using Eigen::MatrixXd;

std::vector<double> coefficients(const GiNaC::ex& polynomial, const GiNaC::symbol& x) {
    std::vector<double> c;
    const GiNaC::ex p = polynomial.expand();
    for (int k = 0; k <= p.degree(x); ++k) c.push_back(to_double(p.coeff(x, k)));
    return c;
}

// One controller row u_r = Σ_k C_rk e_k over the row's least common
// denominator (exact), so that a row's realisation has no duplicated poles:
// two entries with an integrator realised apart would leave a second, loose
// integrator in the loop, a closed-loop pole at 0 the controller does not have.
StateSpace realise_row(const std::vector<ir::TransferFunction>& row, std::size_t r) {
    using ir::polynomial;
    const GiNaC::symbol x("x");
    std::vector<std::vector<double>> numerators(row.size(), std::vector<double>{0.0});
    const ir::RowDenominator denominator = ir::row_common_denominator(row, x);
    if (denominator.all_zero) return realise_common({1.0}, numerators);
    if (!denominator.common)  // the front end refuses this row already; kept for IR built elsewhere
        throw SpecError(row[denominator.failing_entry].where, ir::irrational_row_message(r + 1));
    const GiNaC::ex& common = *denominator.common;
    std::vector<std::size_t> nonzero;
    for (std::size_t k = 0; k < row.size(); ++k)
        if (!(row[k].numerator.size() == 1 && row[k].numerator[0].is_zero())) nonzero.push_back(k);
    for (std::size_t k : nonzero) {
        const GiNaC::ex factor = GiNaC::normal(common / polynomial(row[k].denominator, x));
        numerators[k] = coefficients(GiNaC::normal(polynomial(row[k].numerator, x) * factor), x);
    }
    return realise_common(coefficients(common, x), numerators);
}

}  // namespace

DenominatorConditioning denominator_conditioning(const ir::Controller& c) {
    DenominatorConditioning result;
    const bool in_z = c.domain == ir::ControllerDomain::discrete;
    for (std::size_t r = 0; r < c.matrix.size(); ++r) {
        const GiNaC::symbol x("x");
        const ir::RowDenominator denominator = ir::row_common_denominator(c.matrix[r], x);
        if (denominator.all_zero || !denominator.common) continue;
        const std::vector<double> d = coefficients(*denominator.common, x);
        for (int i = 0; i <= 280; ++i) {  // 20 a decade
            const double w = in_z ? 3.14159265358979323846 * std::pow(10.0, -7.0 + i / 40.0) : std::pow(10.0, -4.0 + i / 20.0);
            if (in_z && w > 3.14159265358979323846) break;
            const std::complex<double> at = in_z ? std::polar(1.0, w) : std::complex<double>(0.0, w);
            std::complex<double> value = 0.0;
            double size = 0.0, power = 1.0;
            for (std::size_t k = d.size(); k-- > 0;) value = value * at + d[k];
            for (double coefficient : d) {
                size += std::abs(coefficient) * power;
                power *= std::abs(at);
            }
            const double kappa = size / std::abs(value);
            if (!(kappa <= result.worst)) {
                result.worst = kappa;
                result.frequency = w;
                result.row = r;
            }
        }
    }
    return result;
}

StateSpace realise_controller(const ir::Controller& c) {
    std::vector<StateSpace> rows;
    Index states = 0;
    for (std::size_t r = 0; r < c.matrix.size(); ++r) {
        rows.push_back(realise_row(c.matrix[r], r));
        states += rows.back().A.rows();
    }
    const auto inputs = static_cast<Index>(c.matrix.front().size());
    const auto outputs = static_cast<Index>(c.matrix.size());
    StateSpace k;
    k.A = MatrixXd::Zero(states, states);
    k.B = MatrixXd::Zero(states, inputs);
    k.C = MatrixXd::Zero(outputs, states);
    k.D = MatrixXd::Zero(outputs, inputs);
    Index at = 0;
    for (Index r = 0; r < outputs; ++r) {
        const auto& row = rows[static_cast<std::size_t>(r)];
        const Index n = row.A.rows();
        if (n > 0) {
            k.A.block(at, at, n, n) = row.A;
            k.B.middleRows(at, n) = row.B;
            k.C.block(r, at, 1, n) = row.C;
        }
        k.D.row(r) = row.D;
        for (Index i = 0; i < n; ++i) k.states.push_back(fmt::format("controller {} state {}", r + 1, i + 1));
        at += n;
    }
    return k;
}

}  // namespace ambc::solve

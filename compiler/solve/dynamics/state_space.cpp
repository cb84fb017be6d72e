#include "solve/dynamics/state_space.hpp"

#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <cmath>

#include "solve/dynamics/eigenvalues.hpp"
#include "solve/nominal.hpp"

namespace ambc::solve {

using cd = std::complex<double>;

std::vector<double> polynomial_product(const std::vector<double>& a, const std::vector<double>& b) {
    std::vector<double> r(a.size() + b.size() - 1, 0.0);
    for (std::size_t i = 0; i < a.size(); ++i)
        for (std::size_t j = 0; j < b.size(); ++j) r[i + j] += a[i] * b[j];
    return r;
}

cd polynomial_at(const std::vector<double>& c, cd s) {
    cd v = 0.0;
    for (std::size_t k = c.size(); k-- > 0;) v = v * s + c[k];
    return v;
}

// Divides numerator and denominator by the denominator's leading coefficient.
Rational monic(Rational r) {
    while (r.denominator.size() > 1 && r.denominator.back() == 0.0) r.denominator.pop_back();
    const double lead = r.denominator.back();
    for (auto& c : r.numerator) c /= lead;
    for (auto& c : r.denominator) c /= lead;
    r.numerator.resize(r.denominator.size(), 0.0);
    return r;
}

bool same_polynomial(const std::vector<double>& a, const std::vector<double>& b) {
    if (a.size() != b.size()) return false;
    double scale = 0;
    for (double c : a) scale = std::max(scale, std::abs(c));
    for (std::size_t i = 0; i < a.size(); ++i)
        if (std::abs(a[i] - b[i]) > 1e-12 * scale) return false;
    return true;
}


MisoRealisation realise_miso(const std::vector<double>& monic_denominator, const std::vector<std::vector<double>>& numerators) {
    const auto n = static_cast<Eigen::Index>(monic_denominator.size() - 1);
    const auto inputs = static_cast<Eigen::Index>(numerators.size());
    MisoRealisation r{Eigen::MatrixXd::Zero(n, n), Eigen::MatrixXd::Zero(n, inputs), Eigen::RowVectorXd::Zero(n),
           Eigen::RowVectorXd::Zero(inputs)};
    for (Eigen::Index i = 0; i < n; ++i) {
        r.A(i, 0) = -monic_denominator[static_cast<std::size_t>(n - 1 - i)];
        if (i + 1 < n) r.A(i, i + 1) = 1.0;
    }
    if (n > 0) r.C(0) = 1.0;
    for (Eigen::Index j = 0; j < inputs; ++j) {
        std::vector<double> b = numerators[static_cast<std::size_t>(j)];
        b.resize(static_cast<std::size_t>(n + 1), 0.0);
        const double direct = b[static_cast<std::size_t>(n)];
        r.D(j) = direct;
        for (Eigen::Index i = 0; i < n; ++i) {
            const auto k = static_cast<std::size_t>(n - 1 - i);
            r.B(i, j) = b[k] - direct * monic_denominator[k];
        }
    }
    return r;
}

Eigen::MatrixXd block_diagonal(const Eigen::MatrixXd& block, Eigen::Index copies) {
    Eigen::MatrixXd r = Eigen::MatrixXd::Zero(block.rows() * copies, block.cols() * copies);
    // An empty block (an amplifier without states) has a null data pointer, and
    // Eigen would offset it: undefined behaviour, reported by UBSan.
    if (block.size() == 0) return r;
    for (Eigen::Index k = 0; k < copies; ++k) r.block(k * block.rows(), k * block.cols(), block.rows(), block.cols()) = block;
    return r;
}

// Zeroes round-off where the exact entry is 0. The scale is the smaller of the
// entry's row and column maxima, not the whole matrix's: an eddy-lag
// approximation over several decades has genuine entries 1e-14 of the
// largest (its slowest poles), and zeroing those changed the model's response
// by a factor 5 at 1 mHz (found by solve/dynamics_check).
void zero_round_off(Eigen::MatrixXd& m) {
    if (m.size() == 0) return;
    const Eigen::VectorXd row_scale = m.cwiseAbs().rowwise().maxCoeff();
    const Eigen::RowVectorXd column_scale = m.cwiseAbs().colwise().maxCoeff();
    for (Eigen::Index c = 0; c < m.cols(); ++c)
        for (Eigen::Index r = 0; r < m.rows(); ++r)
            if (std::abs(m(r, c)) <= 1e-14 * std::min(row_scale(r), column_scale(c))) m(r, c) = 0.0;
}

StateSpace state_space_of(const MisoRealisation& miso) {
    StateSpace s;
    s.A = miso.A;
    s.B = miso.B;
    s.C = miso.C;
    s.D = miso.D;
    return s;
}

cd Rational::operator()(cd s) const { return polynomial_at(numerator, s) / polynomial_at(denominator, s); }

Rational to_rational(const ir::TransferFunction& tf) {
    Rational r;
    for (const auto& c : tf.numerator) r.numerator.push_back(to_double(c));
    for (const auto& c : tf.denominator) r.denominator.push_back(to_double(c));
    return r;
}

std::vector<cd> poles(const Eigen::MatrixXd& A) { return balanced_eigenvalues(A); }

Eigen::MatrixXcd frequency_response(const StateSpace& m, cd s) {
    const auto n = m.A.rows();
    if (n == 0) return m.D.cast<cd>();
    const Eigen::MatrixXcd resolvent = s * Eigen::MatrixXcd::Identity(n, n) - m.A.cast<cd>();
    return m.C.cast<cd>() * resolvent.partialPivLu().solve(m.B.cast<cd>()) + m.D.cast<cd>();
}

StateSpace realise(const Rational& tf) {
    const Rational r = monic(tf);
    return state_space_of(realise_miso(r.denominator, {r.numerator}));
}

StateSpace realise_common(const std::vector<double>& denominator, const std::vector<std::vector<double>>& numerators) {
    Rational r{{}, denominator};
    r = monic(r);
    const double lead = [&] {
        std::size_t top = denominator.size();
        while (top > 1 && denominator[top - 1] == 0.0) --top;
        return denominator[top - 1];
    }();
    std::vector<std::vector<double>> scaled = numerators;
    for (auto& n : scaled) {
        for (auto& c : n) c /= lead;
        n.resize(r.denominator.size(), 0.0);
    }
    return state_space_of(realise_miso(r.denominator, scaled));
}

DiscreteStateSpace tustin(const StateSpace& c, double T) {
    const auto n = c.A.rows();
    DiscreteStateSpace d;
    d.sample_time = T;
    if (n == 0) {
        d.A = c.A;
        d.B = c.B;
        d.C = c.C;
        d.D = c.D;
        d.delta = c.A;
        return d;
    }
    // With M = I − AT/2: A' = M⁻¹(I + AT/2), B' = M⁻¹ B T, C' = C M⁻¹,
    // D' = D + C M⁻¹ B T/2, so that C'(zI − A')⁻¹B' + D' = C(sI − A)⁻¹B + D
    // at s = (2/T)(z − 1)/(z + 1) exactly (zI − A' = M⁻¹ (z + 1)(T/2)(sI − A)).
    const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(I - c.A * (T / 2));
    d.A = lu.solve(I + c.A * (T / 2));
    d.B = lu.solve(c.B) * T;
    const Eigen::MatrixXd inverse = lu.inverse();
    d.C = c.C * inverse;
    d.D = c.D + c.C * lu.solve(c.B) * (T / 2);
    d.delta = lu.solve(c.A);  // (A' − I)/T = M⁻¹ (I + AT/2 − M)/T
    return d;
}

Eigen::MatrixXcd frequency_response(const DiscreteStateSpace& m, cd z) {
    return frequency_response(StateSpace{m.A, m.B, m.C, m.D, {}, {}, {}}, z);
}

DiscreteStateSpace discretise(const StateSpace& c, double T) {
    const auto n = c.A.rows(), k = c.B.cols();
    Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(n + k, n + k);
    augmented.topLeftCorner(n, n) = c.A * T;
    augmented.topRightCorner(n, k) = c.B * T;
    const Eigen::MatrixXd phi = augmented.exp();
    DiscreteStateSpace d;
    d.A = phi.topLeftCorner(n, n);
    d.B = phi.topRightCorner(n, k);
    d.C = c.C;
    d.D = c.D;
    d.sample_time = T;
    if (n > 0) {
        Eigen::MatrixXd integral = Eigen::MatrixXd::Zero(2 * n, 2 * n);
        integral.topLeftCorner(n, n) = c.A * T;
        integral.topRightCorner(n, n) = Eigen::MatrixXd::Identity(n, n) * T;
        const Eigen::MatrixXd gamma = Eigen::MatrixXd(integral.exp()).topRightCorner(n, n);  // ∫_0^T exp(Aτ) dτ
        d.delta = c.A * gamma / T;
    } else {
        d.delta = c.A;
    }
    return d;
}

}  // namespace ambc::solve

#include "solve/bias_linearization.hpp"

#include <cmath>
#include <random>

namespace ambc::solve {

Eigen::MatrixXd separation_matrix(std::size_t p, std::size_t j) {
    const auto size = static_cast<Eigen::Index>(p + 1);
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(size, size);
    const auto k = static_cast<Eigen::Index>(j + 1);
    M(0, k) = M(k, 0) = 0.5;
    return M;
}

double eq27_residual(const std::vector<Eigen::MatrixXd>& X, const Eigen::MatrixXd& W) {
    double worst = 0;
    for (std::size_t j = 0; j < X.size(); ++j)
        worst = std::max(worst, (W.transpose() * X[j] * W - separation_matrix(X.size(), j)).cwiseAbs().maxCoeff());
    return worst;
}

Eigen::VectorXd eq27_residual_vector(const std::vector<Eigen::MatrixXd>& X, const Eigen::MatrixXd& W) {
    const std::size_t p = X.size();
    const Eigen::Index q = W.cols();
    Eigen::VectorXd r(static_cast<Eigen::Index>(p) * q * (q + 1) / 2);
    Eigen::Index row = 0;
    for (std::size_t j = 0; j < p; ++j) {
        const Eigen::MatrixXd R = W.transpose() * X[j] * W - separation_matrix(p, j);
        for (Eigen::Index a = 0; a < q; ++a)
            for (Eigen::Index b = a; b < q; ++b) r(row++) = R(a, b);
    }
    return r;
}

Eigen::MatrixXd eq27_jacobian(const std::vector<Eigen::MatrixXd>& X, const Eigen::MatrixXd& W) {
    const std::size_t p = X.size();
    const Eigen::Index m = W.rows(), q = W.cols();
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(p) * q * (q + 1) / 2, m * q);
    Eigen::Index row = 0;
    for (std::size_t j = 0; j < p; ++j) {
        const Eigen::MatrixXd XW = X[j] * W;  // X_j symmetric: d(w_a'X w_b) = (X w_b)'dw_a + (X w_a)'dw_b
        for (Eigen::Index a = 0; a < q; ++a)
            for (Eigen::Index b = a; b < q; ++b) {
                J.block(row, a * m, 1, m) += XW.col(b).transpose();
                J.block(row, b * m, 1, m) += XW.col(a).transpose();
                ++row;
            }
    }
    return J;
}

NewtonResult newton_solve(const std::vector<Eigen::MatrixXd>& X, Eigen::MatrixXd W, int max_iterations) {
    NewtonResult result;
    const Eigen::Index m = W.rows(), q = W.cols();
    Eigen::VectorXd r = eq27_residual_vector(X, W);
    double norm = r.norm();
    int it = 0;
    for (; it < max_iterations && r.cwiseAbs().maxCoeff() > 1e-15; ++it) {
        const Eigen::MatrixXd J = eq27_jacobian(X, W);
        const Eigen::VectorXd step = J.completeOrthogonalDecomposition().solve(-r);  // eq 72
        double delta = 1.0;                                                          // Δ of eq 73
        bool improved = false;
        for (int halving = 0; halving < 30; ++halving, delta *= 0.5) {
            Eigen::MatrixXd trial = W + delta * Eigen::Map<const Eigen::MatrixXd>(step.data(), m, q);
            Eigen::VectorXd r_trial = eq27_residual_vector(X, trial);
            if (r_trial.norm() < norm) {
                W = std::move(trial);
                r = std::move(r_trial);
                norm = r.norm();
                improved = true;
                break;
            }
        }
        if (!improved) break;  // at the floor of rounding, or stuck at a non-solution
    }
    result.W = std::move(W);
    result.iterations = it;
    result.residual = eq27_residual(X, result.W);
    result.converged = std::isfinite(result.residual) && result.residual <= eq27_tolerance;
    return result;
}

ConstraintCount eq27_count(std::size_t m, std::size_t p) {
    return {p * (p + 1) * (p + 2) / 2, m * (p + 1) - 1};
}

std::vector<Eigen::MatrixXd> multistart(const std::vector<Eigen::MatrixXd>& X, int starts, std::uint64_t seed) {
    std::vector<Eigen::MatrixXd> found;
    if (X.empty() || X[0].rows() == 0) return found;
    const Eigen::Index m = X[0].rows(), q = static_cast<Eigen::Index>(X.size()) + 1;
    double scale = 0;
    for (const auto& x : X) scale = std::max(scale, x.cwiseAbs().maxCoeff());
    if (!(scale > 0)) return found;
    // Entries of order 1/sqrt(|X|) make W'XW of order one, like M_j.
    const double amplitude = 1.0 / std::sqrt(scale);
    std::mt19937_64 rng(seed);
    for (int s = 0; s < starts; ++s) {
        Eigen::MatrixXd W0(m, q);
        for (Eigen::Index c = 0; c < q; ++c)
            for (Eigen::Index r = 0; r < m; ++r) {
                const double unit = static_cast<double>(rng() >> 11) * 0x1.0p-53;  // [0, 1), platform-independent
                W0(r, c) = amplitude * (2 * unit - 1);
            }
        auto result = newton_solve(X, std::move(W0));
        if (result.converged) found.push_back(std::move(result.W));
    }
    return found;
}

std::optional<Eigen::MatrixXd> exact_transfer(const Eigen::MatrixXd& V, const Eigen::MatrixXd& K_to,
                                              const Eigen::MatrixXd& pole_currents_from) {
    if (K_to.cols() == 0) return std::nullopt;
    const Eigen::MatrixXd target = V * pole_currents_from;  // the flux densities to reproduce
    const Eigen::MatrixXd A = V * K_to;
    // eq 50 is the normal-equation form; the orthogonal decomposition is the
    // same least-squares solution without squaring the condition number.
    Eigen::MatrixXd W = A.completeOrthogonalDecomposition().solve(target);
    const double misfit = (A * W - target).norm();
    if (!(misfit <= 1e-10 * target.norm())) return std::nullopt;
    return W;
}

std::optional<Eigen::MatrixXd> normalise_force_columns(const std::vector<Eigen::MatrixXd>& X, const Eigen::MatrixXd& W) {
    const std::size_t p = X.size();
    const auto pp = static_cast<Eigen::Index>(p);
    Eigen::MatrixXd G(pp, pp);
    for (std::size_t k = 0; k < p; ++k) {
        const Eigen::RowVectorXd row = 2.0 * W.col(0).transpose() * X[k] * W.rightCols(pp);
        G.row(static_cast<Eigen::Index>(k)) = row;
    }
    Eigen::FullPivLU<Eigen::MatrixXd> lu(G);
    if (!lu.isInvertible()) return std::nullopt;
    Eigen::MatrixXd out = W;
    out.rightCols(pp) = W.rightCols(pp) * lu.inverse();
    return out;
}

}  // namespace ambc::solve

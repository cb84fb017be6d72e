#include "solve/direct_minimisation.hpp"

#include <cmath>

namespace ambc::solve {

using Eigen::MatrixXd;
using Eigen::VectorXd;

DirectResult direct_minimise(const PowerOptimalProblem& p, const VectorXd& force) {
    const Eigen::Index s = p.set_count(), k = p.dof_count();
    double y_scale = 0;
    for (const auto& y : p.Y) y_scale = std::max(y_scale, y.cwiseAbs().maxCoeff());
    const double c0 = p.bias.cwiseAbs().maxCoeff();
    const double f0 = std::max(force.cwiseAbs().maxCoeff(), y_scale * c0 * c0);
    // x = i/c0, constraints in units of f0, cost in units of ‖Q‖ c0².
    std::vector<MatrixXd> y;
    for (const auto& m : p.Y) y.push_back(m * (c0 * c0 / f0));
    const MatrixXd q = p.Q / p.Q.cwiseAbs().maxCoeff();
    const VectorXd x0 = p.bias / c0;
    const VectorXd phi = force / f0;

    VectorXd x = x0, mu = VectorXd::Zero(k);
    double rho = 10;
    const auto constraints = [&](const VectorXd& v) {
        VectorXd c(k);
        for (Eigen::Index j = 0; j < k; ++j) c(j) = v.dot(y[static_cast<std::size_t>(j)] * v) - phi(j);
        return c;
    };
    const auto merit = [&](const VectorXd& v) {
        const VectorXd c = constraints(v);
        return (v - x0).dot(q * (v - x0)) + mu.dot(c) + 0.5 * rho * c.squaredNorm();
    };
    double previous_violation = constraints(x).cwiseAbs().maxCoeff();
    DirectResult result;
    for (int outer = 0; outer < 200; ++outer) {
        for (int inner = 0; inner < 200; ++inner) {
            const VectorXd c = constraints(x);
            VectorXd g = 2 * q * (x - x0);
            MatrixXd h = 2 * q;
            for (Eigen::Index j = 0; j < k; ++j) {
                const auto& yj = y[static_cast<std::size_t>(j)];
                const VectorXd dc = 2 * yj * x;
                const double weight = mu(j) + rho * c(j);
                g += weight * dc;
                h += 2 * weight * yj + rho * dc * dc.transpose();
            }
            if (g.cwiseAbs().maxCoeff() < 1e-15 * std::max(1.0, rho)) break;
            double shift = 0;
            Eigen::LLT<MatrixXd> llt(h);
            while (llt.info() != Eigen::Success) {
                shift = shift == 0 ? 1e-8 * h.cwiseAbs().maxCoeff() : 10 * shift;
                llt.compute(h + shift * MatrixXd::Identity(s, s));
            }
            const VectorXd step = -llt.solve(g);
            const double m0 = merit(x);
            double t = 1;
            while (t > 1e-12 && merit(x + t * step) > m0 + 1e-4 * t * g.dot(step)) t *= 0.5;
            const VectorXd next = x + t * step;
            const bool stalled = (next - x).cwiseAbs().maxCoeff() < 1e-16 * std::max(1.0, x.cwiseAbs().maxCoeff());
            x = next;
            if (stalled) break;
        }
        const VectorXd c = constraints(x);
        const double violation = c.cwiseAbs().maxCoeff();
        result.outer_iterations = outer + 1;
        if (violation < 1e-14) {
            result.currents = c0 * x;
            result.constraint_error = violation;
            return result;
        }
        mu += rho * c;
        if (violation > 0.25 * previous_violation) rho = std::min(rho * 10, 1e12);
        previous_violation = violation;
    }
    throw PowerOptimalError("direct minimisation did not converge");
}

}  // namespace ambc::solve

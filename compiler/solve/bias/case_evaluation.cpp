#include "solve/bias/case_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "solve/bias/bias_linearization.hpp"
#include "solve/bias/capacity_optimiser.hpp"

namespace ambc::solve {

namespace {
constexpr double pi = 3.14159265358979323846;
}  // namespace

using Eigen::Index;
using Eigen::MatrixXd;

void evaluate_case(CaseSolution& c, const CaseEvaluationSetting& s, const MatrixXd& Vs, const LinearizationSystem& system) {
    const Capacity cap = worst_direction_capacity(Vs, c.W, s.result.capacity_dofs, s.result.saturation);
    c.W = balanced(c.W, cap.zeta);
    const double bsat = *s.result.saturation;
    if (s.fixed_bias)
        c.bias = *s.fixed_bias;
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
        for (int k : s.result.capacity_dofs) control += Y(i, k + 1) * Y(i, k + 1);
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
        c.limiting_direction = Eigen::VectorXd(static_cast<Index>(s.result.capacity_dofs.size()));
        for (std::size_t k = 0; k < s.result.capacity_dofs.size(); ++k)
            c.limiting_direction(static_cast<Index>(k)) =
                (Y(i, 0) < -bias_noise ? -1.0 : 1.0) * Y(i, s.result.capacity_dofs[k] + 1) / controls[ui];
        break;
    }
    c.load_capacity = worst;
    const auto p = static_cast<Index>(s.model.dof_count);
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
    for (std::size_t k = 0; k < s.model.dof_count; ++k)
        if (s.model.actuator.dofs[k].kind == ir::DofKind::translation) translations.push_back(static_cast<int>(k));
    if (translations.size() >= 2) {
        for (int step = 0; step < 72; ++step) {
            const double angle = step * 5.0;
            Eigen::VectorXd u = Eigen::VectorXd::Zero(p);
            u(translations[0]) = std::cos(angle * pi / 180);
            u(translations[1]) = std::sin(angle * pi / 180);
            c.polar.push_back({angle, capacity_along(Vs, c.W, c.bias, u, bsat)});
        }
    }
    c.residual = eq27_residual(s.nominal.force_matrices(c.K), c.W);
    const KktTest kkt = kkt_test(system, Vs, c.W, s.result.capacity_dofs);
    c.certificate.kkt_residual = kkt.residual;
    c.certificate.active = kkt.active;
    c.certificate.first_order_optimal = kkt.residual <= kkt_tolerance;
    c.certificate.upper_bound = s.result.pole_flux_bound;
    if (s.result.pole_flux_bound && c.load_capacity)
        c.certificate.gap = std::max(0.0, 1 - *c.load_capacity / *s.result.pole_flux_bound);
    c.capacity_back_iron_unlimited =
        worst_direction_capacity(s.result.flux_map_without_back_iron.S * s.nominal.V * c.K, c.W, s.result.capacity_dofs,
                                 s.result.saturation)
            .load_capacity;
}

}  // namespace ambc::solve

// Round trip: the headers ambc wrote for specs/ at build time, compiled into
// this test, against (a) the compiler's own symbolic model and (b) the physics
// the model claims: F = -dE/dq at constant flux = +dE/dq at constant current
// (eq 11-13), by finite differences of the generated functions themselves.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "generated_apis.hpp"
#include "ir/constant_value.hpp"
#include "pipeline.hpp"
#include "solve/nominal.hpp"
#include "frontend/spec_reader.hpp"

namespace {

constexpr double mu0 = 4e-7 * 3.14159265358979323846;
constexpr int samples = 12;

template <typename Array>
double max_abs(const Array& a) {
    double m = 0;
    for (double v : a) m = std::max(m, std::abs(v));
    return m;
}

template <typename Api>
class RoundTrip : public ::testing::Test {
protected:
    using Currents = typename Api::template Currents<double>;
    using Position = typename Api::template Position<double>;

    // The derived model and its numbers at nominal are all these checks need:
    // no solving (ctest runs every test case in a process of its own).
    static void SetUpTestSuite() {
        auto* c = new ambc::Compilation;
        c->model = ambc::model::derive(
            ambc::spec::read_spec_file(std::string(AMBC_SOURCE_DIR) + "/specs/" + Api::spec + ".yaml"));
        c->nominal = ambc::derive_checked_nominal(c->model);
        compilation_ = c;
    }
    static void TearDownTestSuite() {
        delete compilation_;
        compilation_ = nullptr;
    }

    const ambc::model::MagneticModel& model() const { return compilation_->model; }

    // A displacement of each dof that moves some gap by a fifth of the smallest nominal gap.
    Position amplitudes() const {
        const auto& mdl = model();
        double smallest_gap = 1e300;
        for (const auto& g : mdl.gaps) smallest_gap = std::min(smallest_gap, ambc::solve::to_double(g.subs(mdl.nominal)));
        Position a{};
        for (std::size_t k = 0; k < Api::p; ++k) {
            double steepest = 0;
            for (const auto& dg : mdl.gap_gradient[k])
                steepest = std::max(steepest, std::abs(ambc::solve::to_double(dg.subs(mdl.nominal))));
            a[k] = 0.2 * smallest_gap / steepest;
        }
        return a;
    }

    Position random_position(std::mt19937_64& rng) const {
        std::uniform_real_distribution<double> u(-1.0, 1.0);
        Position q = Api::template nominal_position<double>();
        const Position a = amplitudes();
        for (std::size_t k = 0; k < Api::p; ++k) q[k] += a[k] * u(rng);
        return q;
    }

    static Currents random_currents(std::mt19937_64& rng) {
        std::uniform_real_distribution<double> u(-5.0, 5.0);
        Currents i{};
        for (auto& v : i) v = u(rng);
        return i;
    }

    GiNaC::exmap point(const Currents& i, const Position& q) const {
        GiNaC::exmap at;
        for (std::size_t k = 0; k < Api::m; ++k) at[model().currents[k]] = GiNaC::numeric(i[k]);
        for (std::size_t k = 0; k < Api::p; ++k) at[model().position[k]] = GiNaC::numeric(q[k]);
        return at;
    }

    static inline ambc::Compilation* compilation_ = nullptr;
};

using AllGenerated = AllGeneratedApis;
TYPED_TEST_SUITE(RoundTrip, AllGenerated);

TYPED_TEST(RoundTrip, SizesMatchTheCompilersModel) {
    EXPECT_EQ(TypeParam::n, this->model().pole_count);
    EXPECT_EQ(TypeParam::m, this->model().current_count);
    EXPECT_EQ(TypeParam::p, this->model().dof_count);
}

// The header's three kinds of current. For any coil currents c (failed coils'
// entries too, which the amplifiers cannot drive), the independent currents
// independent_currents(c) make the same flux and force as the pole currents
// the coils drive: against V_nominal times those pole currents, and against
// the compiler's X_j in coil currents (eq 16 with the wiring for K). Exact for
// coils of different sizes with a flux-free combination (radial8_series),
// where K'I or K⁺I would not be.
TYPED_TEST(RoundTrip, CoilCurrentsConvertExactlyToIndependentCurrents) {
    using Api = TypeParam;
    const auto& mdl = this->model();
    const auto& sets = mdl.actuator.coils.sets;
    ASSERT_EQ(Api::coils, sets.size());
    std::mt19937_64 rng(12);
    std::uniform_real_distribution<double> u(-5.0, 5.0);
    // X_j in coil currents: the wiring T, a failed coil's column zero (it carries nothing).
    Eigen::MatrixXd T = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(Api::n), static_cast<Eigen::Index>(Api::coils));
    for (int s : mdl.coils.alive_sets)
        for (const auto& member : sets[static_cast<std::size_t>(s)].members) T(member.pole, s) = member.sign;
    const auto X_coil = this->compilation_->nominal.force_matrices(T);
    const auto q0 = Api::template nominal_position<double>();
    for (int sample = 0; sample < samples; ++sample) {
        // î -> c -> î is the identity, and K î = T c.
        const auto i = this->random_currents(rng);
        const auto c_of_i = Api::coil_currents(i);
        const auto back = Api::independent_currents(c_of_i);
        for (std::size_t k = 0; k < Api::m; ++k) EXPECT_NEAR(back[k], i[k], 1e-12 * max_abs(i));
        const auto I = Api::pole_currents(i), I_of_c = Api::pole_currents_of_coils(c_of_i);
        for (std::size_t j = 0; j < Api::n; ++j) EXPECT_NEAR(I_of_c[j], I[j], 1e-12 * max_abs(i)) << "pole " << j + 1;

        typename Api::template CoilCurrents<double> c{};
        for (auto& v : c) v = u(rng);
        const auto i_of_c = Api::independent_currents(c);
        const auto driven = Api::pole_currents_of_coils(c);
        const auto b = Api::flux(i_of_c, q0);
        const auto& V = Api::template V_nominal<double>();
        double b_scale = 1e-30;
        for (double v : b) b_scale = std::max(b_scale, std::abs(v));
        for (std::size_t j = 0; j < Api::n; ++j) {
            double b_direct = 0;
            for (std::size_t l = 0; l < Api::n; ++l) b_direct += V[j][l] * driven[l];
            EXPECT_NEAR(b[j], b_direct, 1e-11 * b_scale) << Api::spec << " pole " << j + 1;
        }
        const auto f = Api::force(i_of_c, q0);
        const Eigen::Map<const Eigen::VectorXd> cv(c.data(), static_cast<Eigen::Index>(c.size()));
        for (std::size_t k = 0; k < Api::p; ++k) {
            const double f_direct = cv.dot(X_coil[k] * cv);
            const double f_scale = cv.squaredNorm() * X_coil[k].cwiseAbs().maxCoeff();
            EXPECT_NEAR(f[k], f_direct, 1e-11 * f_scale) << Api::spec << " dof " << k;
        }
    }
}

TYPED_TEST(RoundTrip, GapsFluxAndForceEqualTheSymbolicModel) {
    std::mt19937_64 rng(20261213);
    for (int s = 0; s < samples; ++s) {
        const auto i = this->random_currents(rng);
        const auto q = this->random_position(rng);
        const auto at = this->point(i, q);
        const auto& mdl = this->model();

        const auto g = TypeParam::gaps(q);
        for (std::size_t j = 0; j < TypeParam::n; ++j)
            EXPECT_NEAR(g[j], ambc::solve::to_double(mdl.gaps[j].subs(at)), 1e-15) << "pole " << j + 1;

        const auto b = TypeParam::flux(i, q);
        const double b_scale = max_abs(b);
        for (std::size_t j = 0; j < TypeParam::n; ++j)
            EXPECT_NEAR(b[j], ambc::solve::to_double(mdl.flux[j].subs(at)), 1e-12 * b_scale) << "pole " << j + 1;

        const auto f = TypeParam::force(i, q);
        const double f_scale = max_abs(f) + 1e-9;
        for (std::size_t k = 0; k < TypeParam::p; ++k)
            EXPECT_NEAR(f[k], ambc::solve::to_double(mdl.force[k].subs(at)), 1e-11 * f_scale) << "dof " << k;

        EXPECT_NEAR(TypeParam::energy(i, q), ambc::solve::to_double(mdl.energy.subs(at)),
                    1e-12 * std::abs(TypeParam::energy(i, q)));
    }
}

// eq 13 at constant flux, and the co-energy form at constant current.
TYPED_TEST(RoundTrip, ForceIsTheEnergyGradient) {
    std::mt19937_64 rng(7);
    const auto amplitude = this->amplitudes();
    // Each pole's path energy per B^2, A^2 R_j(g)/(2 mu0) with R_j = 1/P_gap(g)
    // + l/(mu_r A_fe), P_gap = A/g + (2 k e/pi) ln(1 + pi r/(2 g)) (model/pole_path.hpp;
    // the ideal g A/(2 mu0) of eq 11), written here from the spec's numbers.
    const auto& actuator = this->model().actuator;
    const auto d = [](const GiNaC::ex& e) { return ambc::solve::to_double(e); };
    std::vector<double> area, edge_permeance, edge_offset, iron;
    for (std::size_t j = 0; j < actuator.poles.size(); ++j) {
        area.push_back(d(actuator.poles[j].area));
        const auto& f = actuator.fringing;
        const double edges = f ? 2 * d(f->lengths[j]) + (f->stack_ends ? 2 * d(f->widths[j]) : 0.0) : 0.0;
        edge_permeance.push_back(f ? d(f->factor) * 2 * edges / M_PI : 0.0);
        edge_offset.push_back(f ? M_PI * d(f->reaches[j]) / 2 : 1.0);
        iron.push_back(actuator.iron.permeability ? d(actuator.iron.path_lengths[j]) /
                                                        (d(*actuator.iron.permeability) * d(actuator.iron.path_areas[j]))
                                                  : 0.0);
    }
    for (int s = 0; s < samples; ++s) {
        const auto i = this->random_currents(rng);
        const auto q = this->random_position(rng);
        const auto f = TypeParam::force(i, q);
        const auto b = TypeParam::flux(i, q);
        const double f_scale = max_abs(f) + 1e-9;
        auto energy_at_constant_flux = [&](const auto& position) {
            const auto g = TypeParam::gaps(position);
            double e = 0;
            for (std::size_t j = 0; j < TypeParam::n; ++j) {
                const double permeance = area[j] / g[j] + edge_permeance[j] * std::log1p(edge_offset[j] / g[j]);
                const double reluctance = 1 / permeance + iron[j];  // times mu0
                e += area[j] * area[j] * reluctance * b[j] * b[j] / (2 * mu0);  // eq 11
            }
            return e;
        };
        for (std::size_t k = 0; k < TypeParam::p; ++k) {
            const double h = 1e-5 * amplitude[k];
            auto plus = q, minus = q;
            plus[k] += h;
            minus[k] -= h;
            const double at_constant_flux = -(energy_at_constant_flux(plus) - energy_at_constant_flux(minus)) / (2 * h);
            const double at_constant_current = (TypeParam::energy(i, plus) - TypeParam::energy(i, minus)) / (2 * h);
            EXPECT_NEAR(f[k], at_constant_flux, 1e-7 * f_scale) << "dof " << k;
            EXPECT_NEAR(f[k], at_constant_current, 1e-6 * f_scale) << "dof " << k;
        }
    }
}

TYPED_TEST(RoundTrip, JacobiansAreDerivativesOfTheForce) {
    std::mt19937_64 rng(11);
    const auto amplitude = this->amplitudes();
    for (int s = 0; s < samples; ++s) {
        const auto i = this->random_currents(rng);
        const auto q = this->random_position(rng);
        const auto di = TypeParam::force_current_jacobian(i, q);
        const auto dq = TypeParam::force_position_jacobian(i, q);
        const double f_scale = max_abs(TypeParam::force(i, q)) + 1e-9;
        for (std::size_t c = 0; c < TypeParam::m; ++c) {
            auto plus = i, minus = i;
            plus[c] += 1e-4;
            minus[c] -= 1e-4;
            const auto fp = TypeParam::force(plus, q), fm = TypeParam::force(minus, q);
            for (std::size_t k = 0; k < TypeParam::p; ++k)
                EXPECT_NEAR(di[k][c], (fp[k] - fm[k]) / 2e-4, 1e-7 * f_scale) << "dF" << k << "/di" << c;
        }
        for (std::size_t l = 0; l < TypeParam::p; ++l) {
            const double h = 1e-5 * amplitude[l];
            auto plus = q, minus = q;
            plus[l] += h;
            minus[l] -= h;
            const auto fp = TypeParam::force(i, plus), fm = TypeParam::force(i, minus);
            for (std::size_t k = 0; k < TypeParam::p; ++k)
                EXPECT_NEAR(dq[k][l] * amplitude[l], (fp[k] - fm[k]) / (2 * h) * amplitude[l], 1e-6 * f_scale)
                    << "dF" << k << "/dq" << l;
        }
    }
}

// eq 16: F_j = î' X_j(q) î, with X_j symmetric; and the constexpr data.
TYPED_TEST(RoundTrip, ForceMatricesAndNominalData) {
    std::mt19937_64 rng(13);
    for (int s = 0; s < samples; ++s) {
        const auto i = this->random_currents(rng);
        const auto q = this->random_position(rng);
        const auto x = TypeParam::force_matrices(q);
        const auto f = TypeParam::force(i, q);
        const double f_scale = max_abs(f) + 1e-9;
        for (std::size_t k = 0; k < TypeParam::p; ++k) {
            EXPECT_NEAR(ambc::quadratic_form(x[k], i), f[k], 1e-12 * f_scale + 1e-12);
            for (std::size_t r = 0; r < TypeParam::m; ++r)
                for (std::size_t c = 0; c < TypeParam::m; ++c) EXPECT_EQ(x[k][r][c], x[k][c][r]);
        }
        const auto pole_i = TypeParam::pole_currents(i);
        const auto expected = ambc::multiply(TypeParam::template K<double>(), i);
        for (std::size_t j = 0; j < TypeParam::n; ++j) EXPECT_NEAR(pole_i[j], expected[j], 1e-13 * max_abs(i));
        const auto b_nominal = TypeParam::flux(i, TypeParam::template nominal_position<double>());
        const auto b_from_v = ambc::multiply(TypeParam::template V_nominal<double>(), pole_i);
        for (std::size_t j = 0; j < TypeParam::n; ++j)
            EXPECT_NEAR(b_nominal[j], b_from_v[j], 1e-12 * (max_abs(b_nominal) + 1e-12));
    }

    const auto& nominal = this->compilation_->nominal;
    const auto q0 = TypeParam::template nominal_position<double>();
    const auto x0 = TypeParam::force_matrices(q0);
    const auto amplitude = this->amplitudes();
    for (std::size_t k = 0; k < TypeParam::p; ++k) {
        const double scale = nominal.X[k].cwiseAbs().maxCoeff() + 1e-300;
        for (std::size_t r = 0; r < TypeParam::m; ++r)
            for (std::size_t c = 0; c < TypeParam::m; ++c) {
                EXPECT_EQ(TypeParam::template X_nominal<double>()[k][r][c],
                          nominal.X[k](static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)));
                EXPECT_NEAR(x0[k][r][c], nominal.X[k](static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)),
                            1e-12 * scale);
            }
        // dX_nominal against finite differences of X(q).
        for (std::size_t l = 0; l < TypeParam::p; ++l) {
            const double h = 1e-5 * amplitude[l];
            auto plus = q0, minus = q0;
            plus[l] += h;
            minus[l] -= h;
            const auto xp = TypeParam::force_matrices(plus), xm = TypeParam::force_matrices(minus);
            for (std::size_t r = 0; r < TypeParam::m; ++r)
                for (std::size_t c = 0; c < TypeParam::m; ++c)
                    EXPECT_NEAR(TypeParam::template dX_nominal<double>()[k][l][r][c] * amplitude[l],
                                (xp[k][r][c] - xm[k][r][c]) / (2 * h) * amplitude[l], 1e-6 * scale);
        }
    }
}

// The exact value of a double, so that the reference below is not rounded to
// double on the way in (GiNaC::numeric(double) is a double-precision float).
GiNaC::numeric exactly(double v) {
    int exponent = 0;
    const double fraction = std::frexp(v, &exponent);
    const auto mantissa = static_cast<long>(std::ldexp(fraction, 53));
    return GiNaC::numeric(mantissa) * GiNaC::numeric(2).power(exponent - 53);
}

// The model's expressions at one point in 40-digit arithmetic, each distinct
// subexpression once. GiNaC's subs() + evalf() re-evaluates the whole tree
// after substituting, which took about a minute for the seventeen specs and
// far longer under the sanitizers; this walks the same tree and gives the
// same numbers (powers, products and sums of 40-digit floats). Anything other
// than a number, symbol, constant, sum, product or power falls back to
// subs() + evalf().
class PointEvaluator {
public:
    explicit PointEvaluator(const GiNaC::exmap& at) : at_(at) {}

    GiNaC::numeric operator()(const GiNaC::ex& e) {
        if (const auto found = memo_.find(e); found != memo_.end()) return found->second;
        const GiNaC::numeric value = evaluate(e);
        memo_.emplace(e, value);
        return value;
    }

private:
    GiNaC::numeric evaluate(const GiNaC::ex& e) {
        using GiNaC::is_a;
        if (is_a<GiNaC::symbol>(e)) {
            const auto found = at_.find(e);
            if (found == at_.end()) throw std::runtime_error("PointEvaluator: no value for a symbol");
            return GiNaC::ex_to<GiNaC::numeric>(found->second.evalf());
        }
        if (is_a<GiNaC::add>(e) || is_a<GiNaC::mul>(e)) {
            const bool sum = is_a<GiNaC::add>(e);
            GiNaC::numeric result = sum ? 0 : 1;
            for (std::size_t k = 0; k < e.nops(); ++k) result = sum ? result + (*this)(e.op(k)) : result * (*this)(e.op(k));
            return result;
        }
        if (is_a<GiNaC::power>(e) && is_a<GiNaC::numeric>(e.op(1)))
            return (*this)(e.op(0)).power(GiNaC::ex_to<GiNaC::numeric>(e.op(1)));
        const GiNaC::ex value = (is_a<GiNaC::numeric>(e) || is_a<GiNaC::constant>(e) ? e : e.subs(at_)).evalf();
        if (!is_a<GiNaC::numeric>(value)) throw std::runtime_error("PointEvaluator: not a number");
        return GiNaC::ex_to<GiNaC::numeric>(value);
    }

    struct Hash {
        std::size_t operator()(const GiNaC::ex& e) const { return e.gethash(); }
    };
    const GiNaC::exmap& at_;
    std::unordered_map<GiNaC::ex, GiNaC::numeric, Hash, GiNaC::ex_is_equal> memo_;
};

// Accuracy of the generated arithmetic (issue 17): each function's double
// result against the compiler's model evaluated in 40-digit arithmetic at the
// exact same point (far beyond a long-double evaluation), no worse than 2e-13
// of the function's largest entry, on random points. Reciprocals multiplied
// instead of divided and the node potential's cancellation are what this
// bounds. force_and_jacobians() is held to the same bound.
TYPED_TEST(RoundTrip, ArithmeticIsAccurateAgainstHighPrecision) {
    using Api = TypeParam;
    constexpr double tolerance = 2e-13;
    const auto& mdl = this->model();
    const auto matrices = mdl.force_matrices();
    const ambc::ir::DigitsGuard digits(40);
    std::mt19937_64 rng(20261218);
    double worst = 0.0;
    const auto check = [&](const std::vector<double>& generated, const std::vector<GiNaC::ex>& exact,
                           PointEvaluator& at, const char* what) {
        std::vector<double> reference;
        double scale = 0.0;
        for (const auto& e : exact) {
            reference.push_back(at(e).to_double());
            scale = std::max(scale, std::abs(reference.back()));
        }
        double error = 0.0;
        for (std::size_t k = 0; k < generated.size(); ++k) error = std::max(error, std::abs(generated[k] - reference[k]));
        const double relative = scale > 0.0 ? error / scale : error;
        worst = std::max(worst, relative);
        EXPECT_LE(relative, tolerance) << Api::spec << " " << what;
    };
    // The model's functions, derived once for every point.
    std::vector<GiNaC::ex> ef, edi, edq, ex, eb(mdl.flux.begin(), mdl.flux.end());
    for (std::size_t k = 0; k < Api::p; ++k) {
        ef.push_back(mdl.force[k]);
        for (std::size_t c = 0; c < Api::m; ++c) {
            edi.push_back(mdl.force[k].diff(mdl.currents[c]));
            for (std::size_t r = 0; r < Api::m; ++r)
                ex.push_back(matrices[k](static_cast<unsigned>(c), static_cast<unsigned>(r)));
        }
        for (std::size_t l = 0; l < Api::p; ++l)
            edq.push_back(mdl.force[k].diff(GiNaC::ex_to<GiNaC::symbol>(mdl.position[l])));
    }
    for (int s = 0; s < 4; ++s) {
        const auto i = this->random_currents(rng);
        const auto q = this->random_position(rng);
        // Each coordinate as a 40-digit float, which holds the double exactly.
        GiNaC::exmap at;
        for (std::size_t k = 0; k < Api::m; ++k) at[mdl.currents[k]] = GiNaC::ex(exactly(i[k])).evalf();
        for (std::size_t k = 0; k < Api::p; ++k) at[mdl.position[k]] = GiNaC::ex(exactly(q[k])).evalf();
        PointEvaluator model_at(at);

        const auto f = Api::force(i, q);
        const auto di = Api::force_current_jacobian(i, q);
        const auto dq = Api::force_position_jacobian(i, q);
        const auto x = Api::force_matrices(q);
        const auto b = Api::flux(i, q);
        std::vector<double> gf(f.begin(), f.end()), gdi, gdq, gx, gb(b.begin(), b.end());
        for (std::size_t k = 0; k < Api::p; ++k) {
            for (std::size_t c = 0; c < Api::m; ++c) {
                gdi.push_back(di[k][c]);
                for (std::size_t r = 0; r < Api::m; ++r) gx.push_back(x[k][c][r]);
            }
            for (std::size_t l = 0; l < Api::p; ++l) gdq.push_back(dq[k][l]);
        }
        check(gf, ef, model_at, "force");
        check(gdi, edi, model_at, "force_current_jacobian");
        check(gdq, edq, model_at, "force_position_jacobian");
        check(gx, ex, model_at, "force_matrices");
        check(gb, eb, model_at, "flux");
        check({Api::energy(i, q)}, {mdl.energy}, model_at, "energy");

        // The same arithmetic, shared: equal up to a compiler's contraction into multiply-adds.
        const auto together = Api::force_and_jacobians(i, q);
        std::vector<double> tf(together.force.begin(), together.force.end()), tdi, tdq;
        for (std::size_t k = 0; k < Api::p; ++k) {
            tdi.insert(tdi.end(), together.current_jacobian[k].begin(), together.current_jacobian[k].end());
            tdq.insert(tdq.end(), together.position_jacobian[k].begin(), together.position_jacobian[k].end());
        }
        check(tf, ef, model_at, "force_and_jacobians: force");
        check(tdi, edi, model_at, "force_and_jacobians: current jacobian");
        check(tdq, edq, model_at, "force_and_jacobians: position jacobian");
        for (std::size_t k = 0; k < Api::p; ++k) EXPECT_NEAR(together.force[k], f[k], 1e-15 * (max_abs(f) + 1e-300));
    }
    std::printf("%s: largest error %.2e of the largest entry\n", Api::spec, worst);
}

}  // namespace

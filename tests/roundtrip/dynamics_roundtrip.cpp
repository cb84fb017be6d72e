// The emitted dynamics header compiled back (with the controller-build flags,
// T = float and T = double) and compared with the compiler's own numbers.
#include <gtest/gtest.h>

#include <string>

#include "pipeline.hpp"
#include "thrust/thrust_dynamics.hpp"

namespace {

namespace dyn = ambc::thrust::dynamics;

template <typename T, std::size_t R, std::size_t C>
void expect_equal(const ambc::Matrix<T, R, C>& emitted, const Eigen::MatrixXd& expected, double tolerance,
                  const std::string& what) {
    ASSERT_EQ(static_cast<Eigen::Index>(R), expected.rows()) << what;
    ASSERT_EQ(static_cast<Eigen::Index>(C), expected.cols()) << what;
    for (std::size_t r = 0; r < R; ++r)
        for (std::size_t c = 0; c < C; ++c) {
            const double e = expected(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c));
            if (tolerance == 0.0)
                EXPECT_EQ(static_cast<double>(emitted[r][c]), e) << what << "(" << r << "," << c << ")";
            else
                EXPECT_NEAR(static_cast<double>(emitted[r][c]), e, tolerance * (1 + std::abs(e))) << what;
        }
}

TEST(DynamicsHeader, ThrustMatricesRoundTripExactlyInDoubleAndToFloatPrecision) {
    const auto c = ambc::compile_spec_file(std::string(AMBC_SOURCE_DIR) + "/specs/thrust.yaml");
    ASSERT_TRUE(c.electrical.has_value());
    const auto& e = c.electrical->numbers;
    const auto& d = c.electrical->dynamics;
    expect_equal(dyn::L<double>, e.L, 0.0, "L");
    expect_equal(dyn::Ki<double>, e.Ki, 0.0, "Ki");
    expect_equal(dyn::Kx<double>, e.Kx, 0.0, "Kx");
    expect_equal(dyn::E<double>, e.E, 0.0, "E");
    expect_equal(dyn::actuator::A<double>, d.actuator.A, 0.0, "actuator A");
    expect_equal(dyn::actuator::D<double>, d.actuator.D, 0.0, "actuator D");
    expect_equal(dyn::plant::A<double>, d.plant->A, 0.0, "plant A");
    expect_equal(dyn::plant::B<double>, d.plant->B, 0.0, "plant B");
    expect_equal(dyn::plant::discrete::A<double>, d.plant_discrete->A, 0.0, "plant discrete A");
    expect_equal(dyn::plant::discrete::B<double>, d.plant_discrete->B, 0.0, "plant discrete B");
    EXPECT_EQ(dyn::plant::discrete::sample_time<double>, d.plant_discrete->sample_time);
    expect_equal(dyn::plant::A<float>, d.plant->A, 1e-6, "plant A (float)");
    expect_equal(dyn::plant::discrete::A<float>, d.plant_discrete->A, 1e-6, "plant discrete A (float)");
    // 2 amplifier, 2 + 1 eddy lag (order 1), 2 current and 2 rotor states.
    static_assert(dyn::plant::state_count == 9 && dyn::plant::input_count == 3 && dyn::plant::output_count == 4);
}

}  // namespace

#include "dynamics_float.hpp"

namespace {

void expect_close(const std::vector<double>& f, const std::vector<double>& d, const char* what) {
    ASSERT_EQ(f.size(), d.size());
    double scale = 1e-12;
    for (double v : d) scale = std::max(scale, std::abs(v));
    for (std::size_t i = 0; i < d.size(); ++i) EXPECT_NEAR(f[i], d[i], 1e-5 * scale) << what << " state " << i;
}

TEST(DynamicsHeader, FloatStepMatchesDoubleStep) {
    expect_close(dynamics_float::thrust_step_float(), dynamics_float::thrust_step_double(), "thrust");
    expect_close(dynamics_float::quad4_step_float(), dynamics_float::quad4_step_double(), "quad4_amplifier");
}

// The 4-pole's zero-inductance mode (power paper eq 30) is solved
// algebraically: one state fewer than circuits + amplifiers + rotor.
TEST(DynamicsHeader, SingularInductanceLosesOneState) {
    EXPECT_EQ(dynamics_float::quad4_algebraic_states_removed(), 1u);
    const auto c = ambc::compile_spec_file(std::string(AMBC_TESTS_DIR) + "/dynamics/quad4_amplifier.yaml");
    EXPECT_EQ(c.electrical->dynamics.algebraic_modes, 1);
    // Open loop: the bias makes a negative stiffness in x and y (one unstable pole each).
    int unstable = 0;
    for (const auto& p : c.electrical->dynamics.plant_poles) unstable += p.real() > 1e-9;
    EXPECT_EQ(unstable, 2);
}

}  // namespace

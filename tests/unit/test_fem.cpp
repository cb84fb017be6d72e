// The finite-element check (compiler/fem/): one small case solved by gmsh and
// GetDP, held against the circuit model where the circuit is exact, and
// against physics where it is not.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "fem/fem_check.hpp"
#include "frontend/spec_reader.hpp"
#include "pipeline.hpp"

namespace ambc {
namespace {

// radial8_fem's numbers (specs/radial8_fem.yaml) without B_sat, so the bias
// is the stated default: +-1 A alternating (NSNS), 200 turns.
const char* const spec = R"(name: fem_case
parameters: {g0: 1.0e-3, A: 4.91e-4, N: 200, L: 24.55e-3}
dofs: [x, y]
poles:
  - ring: {count: 8, first_angle: 0, gap: g0 - x*cos(theta) - y*sin(theta), area: A, turns: N}
geometry:
  rotor_radius: 40e-3
  shaft_radius: 20e-3
  pole_width: A/L
  slot_depth: 25e-3
  back_iron: 20e-3
  stack_length: L
)";

class FemCheckTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        const auto actuator = spec::read_spec_text(spec, "fem_case.yaml");
        compilation_ = new Compilation(compile_actuator(actuator));
        fem::FemOptions options;
        options.mesh = 0.5;  // coarse: this is a test of the pipeline and the physics, not of convergence
        options.small = true;
        options.convergence = false;
        options.relative_permeability = 1e5;  // near-ideal iron: the circuit's own assumption
        // A TMPDIR of its own, to see what gmsh and GetDP leave there (issue
        // 24: GetDP's Open MPI left ompi.<host>.<uid>/jf.<n> on every run).
        const std::filesystem::path tmp = std::filesystem::temp_directory_path() / ("ambc_fem_tmpdir_" + std::to_string(::getpid()));
        std::filesystem::create_directories(tmp);
        const char* before = std::getenv("TMPDIR");
        const std::string kept = before ? before : "";
        ::setenv("TMPDIR", tmp.c_str(), 1);
        check_ = new fem::FemCheck(fem::run_fem_check(*compilation_, options));
        if (before) ::setenv("TMPDIR", kept.c_str(), 1);
        else ::unsetenv("TMPDIR");
        left_in_tmpdir_ = new std::string;
        for (const auto& entry : std::filesystem::recursive_directory_iterator(tmp)) *left_in_tmpdir_ += entry.path().string() + " ";
        std::filesystem::remove_all(tmp);
    }
    static void TearDownTestSuite() {
        delete check_;
        delete compilation_;
        delete left_in_tmpdir_;
    }
    static Compilation* compilation_;
    static fem::FemCheck* check_;
    static std::string* left_in_tmpdir_;
};
Compilation* FemCheckTest::compilation_ = nullptr;
fem::FemCheck* FemCheckTest::check_ = nullptr;
std::string* FemCheckTest::left_in_tmpdir_ = nullptr;

TEST_F(FemCheckTest, LeavesNothingInTheTemporaryDirectory) { EXPECT_EQ(*left_in_tmpdir_, ""); }

TEST_F(FemCheckTest, PointsAreTheSmallSet) {
    ASSERT_EQ(check_->points.size(), 3u);
    EXPECT_EQ(check_->plane_dofs, (std::vector<std::string>{"x", "y"}));
    EXPECT_GT(check_->points[0].fe.nodes, 1000u);
}

// Under a face the gap field is nearly uniform and, with iron of mu_r = 1e5,
// B = mu0 (N I - u)/g0 as the circuit says (eq 9): 1 A NSNS on 200 turns
// gives 0.2513 T. (Measured: 0.993 of it at the face's centre, 1.004 as the
// mean over the face at mid-gap, where the corners crowd the flux.)
TEST_F(FemCheckTest, GapFluxDensityAtFaceCentreIsTheCircuits) {
    const auto& p = check_->points[0];
    for (std::size_t k = 0; k < p.circuit_flux_density.size(); ++k) {
        EXPECT_NEAR(std::abs(p.circuit_flux_density[k]), 4e-7 * M_PI * 200 / 1e-3, 1e-6) << "pole " << k + 1;
        EXPECT_NEAR(p.fe.poles[k].centre_flux_density / p.circuit_flux_density[k], 1.0, 0.03) << "pole " << k + 1;
        EXPECT_NEAR(p.fe.poles[k].mean_flux_density / p.circuit_flux_density[k], 1.0, 0.03) << "pole " << k + 1;
    }
}

// A symmetric bias at the centre: no net force, in the circuit exactly and in
// FE to the mesh's asymmetry, against one pole's pull B^2 A/(2 mu0) = 12.3 N.
TEST_F(FemCheckTest, NoForceAtCentreWithSymmetricBias) {
    const auto& p = check_->points[0];
    const double pole_pull = std::pow(4e-7 * M_PI * 200 / 1e-3, 2) * 4.91e-4 / (2 * 4e-7 * M_PI);
    EXPECT_NEAR(p.circuit_force[0], 0.0, 1e-9);
    EXPECT_LT(std::hypot(p.fe.force_x, p.fe.force_y), 0.01 * pole_pull);
}

// A control current along x pulls along x in both models, the FE force a
// little above the ideal circuit's (fringing), and the
// displaced rotor is pulled further out (negative stiffness) in both.
TEST_F(FemCheckTest, ControlAndDisplacementForcesAgreeInSignAndSize) {
    const auto& control = check_->points[1];
    EXPECT_GT(control.circuit_force[0], 1.0);
    EXPECT_NEAR(control.fe_force[0] / control.circuit_force[0], 1.0, 0.1);
    EXPECT_LT(std::abs(control.fe_force[1]), 0.02 * std::abs(control.fe_force[0]));
    const auto& displaced = check_->points[2];
    EXPECT_GT(displaced.position[0], 0.0);
    EXPECT_GT(displaced.circuit_force[0], 0.0);
    EXPECT_GT(displaced.fe_force[0], 0.0);
    EXPECT_NEAR(displaced.fe_force[0] / displaced.circuit_force[0], 1.0, 0.15);
}

// The circuit's fringing (model/pole_path.hpp) is fitted to the FE forces:
// FE, which sees the flux round the faces' edges, pulls harder than A/g
// alone, so the fitted factor is positive, near the textbook's 1, and takes
// most of the difference away. (Measured at this coarse mesh, 3 points, mu_r
// 1e5: k = 0.603, rms 3.1 % -> 0.03 %; on radial8_fem's 25 points, 0.25 g0
// mesh, mu_r 1e4: k = 0.689, rms 2.25 % -> 0.12 %.)
TEST_F(FemCheckTest, FittedFringingClosesTheForceGap) {
    ASSERT_TRUE(check_->fit.has_value());
    const auto& fit = *check_->fit;
    EXPECT_FALSE(fit.at_bound);
    EXPECT_GT(fit.factor, 0.3);
    EXPECT_LT(fit.factor, 1.2);
    EXPECT_GT(fit.rms_before, 0.01);
    EXPECT_LT(fit.rms_after, fit.rms_before / 4);
    // Half the slot opening at the bore: (2 pi 41 mm/8 - 20 mm)/2.
    EXPECT_NEAR(fit.reach, (2 * M_PI * 41e-3 / 8 - 20e-3) / 2, 1e-12);
}

// Slot leakage from the energy the fitted circuit leaves over, against the
// textbook slot permeance mu0 L d/(3 s) (the coil's mmf grows along the slot
// depth d; s the slot's width): between its values for the width at the
// slot's middle (22.0 mm) and at the bore (12.2 mm), 1.17e-8 and 2.11e-8 H.
// (Measured: 2.06e-8 H, energy rms 10.9 % -> 0.03 %.)
TEST_F(FemCheckTest, SlotLeakageFromTheEnergyIsTheTextbooksSlotPermeance) {
    ASSERT_TRUE(check_->fit.has_value());
    const auto& fit = *check_->fit;
    const double mu0 = 4e-7 * M_PI, stack = 24.55e-3, depth = 25e-3;
    const double middle = 2 * M_PI * (41e-3 + depth / 2) / 8 - 20e-3, bore = 2 * M_PI * 41e-3 / 8 - 20e-3;
    EXPECT_GT(fit.leakage, mu0 * stack * depth / (3 * middle));
    EXPECT_LT(fit.leakage, 1.1 * mu0 * stack * depth / (3 * bore));
    EXPECT_GT(fit.energy_rms_before, 0.03);
    EXPECT_LT(fit.energy_rms_after, fit.energy_rms_before / 10);
}

TEST(FemCheck, RefusesASpecWithoutGeometry) {
    const auto actuator = spec::read_spec_text(R"(name: plain
dofs: [x, y]
poles:
  - ring: {count: 4, first_angle: 0, gap: 1.0e-3 - x*cos(theta) - y*sin(theta), area: 4.0e-4, turns: 100}
)", "plain.yaml");
    const auto compilation = compile_actuator(actuator);
    EXPECT_THROW(fem::run_fem_check(compilation, fem::FemOptions{}), SpecError);
}

TEST(FemCheck, RefusesATiltDof) {
    const auto actuator = spec::read_spec_text(R"(name: tilt
dofs: [x, {name: a, kind: rotation}]
poles:
  - {angle: 0, gap: 1.0e-3 - x - 0.05*a, area: 4.0e-4, turns: 100}
  - {angle: pi, gap: 1.0e-3 + x + 0.05*a, area: 4.0e-4, turns: 100}
  - {angle: pi/2, gap: 1.0e-3 - 0.05*a, area: 4.0e-4, turns: 100}
  - {angle: -pi/2, gap: 1.0e-3 + 0.05*a, area: 4.0e-4, turns: 100}
geometry: {rotor_radius: 40e-3, pole_width: 20e-3, slot_depth: 25e-3, back_iron: 20e-3, stack_length: 20e-3}
)", "tilt.yaml");
    const auto compilation = compile_actuator(actuator);
    try {
        fem::run_fem_check(compilation, fem::FemOptions{});
        ADD_FAILURE() << "accepted a tilt dof";
    } catch (const SpecError& e) {
        EXPECT_NE(std::string(e.what()).find("dof 'a'"), std::string::npos) << e.what();
    }
}

// The FE iron is the spec's iron.permeability, or a stated high default.
TEST(FemCheck, IronPermeabilityFromTheSpecOrTheDefault) {
    const std::string poles = R"(dofs: [x, y]
poles:
  - ring: {count: 4, first_angle: 0, gap: 1.0e-3 - x*cos(theta) - y*sin(theta), area: 4.0e-4, turns: 100}
)";
    const auto ideal = spec::read_spec_text("name: ideal\n" + poles, "ideal.yaml");
    EXPECT_EQ(fem::iron_permeability(ideal).relative, fem::default_relative_permeability);
    EXPECT_NE(fem::iron_permeability(ideal).source.find("no iron.permeability"), std::string::npos);
    const auto iron = spec::read_spec_text("name: iron\n" + poles + "iron: {permeability: 2500, path_length: 0.09}\n", "iron.yaml");
    EXPECT_EQ(fem::iron_permeability(iron).relative, 2500.0);
    EXPECT_EQ(fem::iron_permeability(iron).source, "iron.permeability");
}

// The warning when the cross-section's face is not the circuit's pole area.
TEST(FemCheck, WarnsWhenPoleAreaDiffersFromTheCrossSection) {
    const auto actuator = spec::read_spec_text(R"(name: warn
dofs: [x]
poles:
  - {angle: 0, gap: 1.0e-3 - x, area: 4.0e-4, turns: 100}
  - {angle: pi, gap: 1.0e-3 + x, area: 4.0e-4, turns: 100}
geometry: {rotor_radius: 40e-3, pole_width: 20e-3, slot_depth: 25e-3, back_iron: 20e-3, stack_length: 25e-3}
)", "warn.yaml");
    ASSERT_EQ(actuator.warnings.size(), 2u);
    EXPECT_NE(actuator.warnings[0].message.find("0.0005 m^2 differs from pole 1's area 0.0004 m^2"), std::string::npos)
        << actuator.warnings[0].message;
    ASSERT_TRUE(actuator.geometry);
}

}  // namespace
}  // namespace ambc

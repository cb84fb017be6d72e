// The closed loop of a spec with `sensor` and `controller`: plant (amplifiers,
// coils, rotor) + sensor + controller, with V_ref = T u.
//
//   measured plant   y = S(s) q,  q = P(s) V_ref         (S: gain, optional first-order lag)
//   controller       u = C(s) e,  e = −y                 (or C(z) at the amplifier's sample rate)
//   distribution     V_ref = T u
//
// Each loop is solved twice (the dynamics paper's point, §II-A): with the
// plant as derived (back-EMF included, so the stiffness is K_x G_x(s)) and
// with the back-EMF removed (E = 0, the static K_x of the usual model; an
// eddy-current lag, if any, still acts on the whole force). A continuous
// controller with `amplifier: sample_rate` is also solved as the firmware
// runs it: plant and sensor by zero-order hold, controller by Tustin.
//
// Per model: the closed-loop poles with their damping ratios, stability, and
// at each loop break (one controller command opened, the others closed) the
// loop gain L, the gain margins (the range of a gain at that break that keeps
// the loop stable), the phase margin, and the peak of the sensitivity
// S = 1/(1 + L) with its ISO 14839-3 zone.
#pragma once

#include <Eigen/Dense>

#include <complex>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "ir/diagnostics.hpp"
#include "solve/dynamics/state_space.hpp"

namespace ambc::model {
struct MagneticModel;
}

namespace ambc::solve {

struct ElectricalNumbers;
struct ActuatorDynamics;

// ISO 14839-3:2006 (Mechanical vibration — Vibration of rotating machinery
// equipped with active magnetic bearings — Part 3: Evaluation of stability
// margin), the zone limits of the peak of the sensitivity function at each
// control axis: A/B 3 (9.5 dB), B/C 4 (12 dB), C/D 5 (14 dB). Zone A: newly
// commissioned machines; B: unrestricted long-term operation; C: limited
// operation; D: damage may occur. (Limits as cited in Schweitzer & Maslen,
// "Magnetic Bearings", Springer 2009, ch. 13; the standard's own text was not
// available to check against when this was written.)
struct Iso14839Zones {
    static constexpr double a_b = 3.0;
    static constexpr double b_c = 4.0;
    static constexpr double c_d = 5.0;
};
// "A" to "D" for a peak sensitivity (linear, not dB).
std::string iso_14839_3_zone(double sensitivity_peak);

constexpr double no_margin = std::numeric_limits<double>::infinity();

// One loop break: the loop opened at controller command `name`.
struct LoopBreak {
    std::string name;
    // The stable range of a gain k inserted at this break: k in (lower, upper),
    // 1 inside. upper = inf: no finite gain destabilises; lower = 0: the loop
    // stays stable down to zero gain (an open-loop stable plant).
    double gain_margin_upper = no_margin, gain_margin_upper_hz = std::numeric_limits<double>::quiet_NaN();
    double gain_margin_lower = 0.0, gain_margin_lower_hz = std::numeric_limits<double>::quiet_NaN();
    // The smallest distance of arg L from −180° at a gain crossover |L| = 1.
    double phase_margin_deg = no_margin, phase_margin_hz = std::numeric_limits<double>::quiet_NaN();
    double sensitivity_peak = 0.0, sensitivity_peak_hz = 0.0;
    std::string iso_zone;  // "A" … "D"; empty when the loop is unstable
    // For plots: frequencies [Hz] (20 per decade plus the peak), |S| and L there.
    std::vector<double> frequency_hz;
    std::vector<double> sensitivity;
    std::vector<std::complex<double>> loop_gain;
};

struct ClosedLoopModel {
    std::string stiffness;  // "K_x G_x(s)" (back-EMF included) or "static K_x"
    bool discrete = false;  // sampled: poles in z as well
    double sample_time = 0.0;
    // The loop's state matrix (states: plant, sensor, controller) and its
    // response to a force on the rotor: inputs F_ext, outputs q.
    StateSpace closed;
    std::vector<std::complex<double>> poles;    // [1/s]; for a sampled loop ln(z)/T
    std::vector<std::complex<double>> z_poles;  // sampled only
    std::vector<double> damping;                // −Re p/|p| per pole (1 for p = 0 is meaningless: NaN)
    std::vector<double> natural_frequency_hz;   // |p|/2π
    bool stable = false;
    std::string statement;  // one sentence: stable, or which poles are not
    std::vector<LoopBreak> loops;
};

struct ClosedLoopAnalysis {
    std::vector<std::string> commands;  // controller outputs ("u_z" per dof, or "u1" … for a matrix)
    Eigen::MatrixXd distribution;       // circuits x commands: V_ref = T u
    bool default_distribution = false;  // T from K_i (see closed_loop.cpp), not from the spec
    std::vector<double> sensor_gain;          // per dof [V/m, V/rad]
    std::vector<double> sensor_bandwidth_hz;  // per dof, NaN: none
    bool discrete_controller = false;
    StateSpace controller;  // continuous realisation (empty for a discrete one); inputs e per dof, outputs u
    // The controller as firmware runs it at the amplifier's sample rate: the
    // spec's own z-domain law, or the continuous one by Tustin. Absent for a
    // continuous controller without `sample_rate`.
    std::optional<DiscreteStateSpace> controller_discrete;
    ClosedLoopModel band_limited;      // K_x G_x(s): the model as derived
    ClosedLoopModel static_stiffness;  // static K_x (E = 0)
    std::optional<ClosedLoopModel> sampled;  // continuous controller by Tustin, plant by zero-order hold
    // At the spec's `controller`, one per unstable loop a designer builds:
    // the model as derived and the loop as firmware runs it (the static-K_x
    // model is the paper's comparison, unstable by design in its example).
    std::vector<Diagnostic> warnings;
};

// Throws SpecError (at the controller) for a controller that cannot be
// realised with the model's sizes.
ClosedLoopAnalysis analyse_closed_loop(const model::MagneticModel& model, const ElectricalNumbers& numbers,
                                       const ActuatorDynamics& dynamics);

}  // namespace ambc::solve

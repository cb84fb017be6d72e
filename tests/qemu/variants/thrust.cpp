// The C++ variant of thrust (the dynamics paper's double-acting thrust
// bearing, Table I): its base header and the state-space models and
// controller of thrust_dynamics.hpp, one sample each. A step's state goes in
// with the inputs and comes back, advanced, after the outputs.
#include "thrust/thrust_dynamics.hpp"

#include "cpp_variant.hpp"

namespace ambc_qemu_thrust {
#define AMBC_QEMU_SPEC thrust
namespace spec = ambc::thrust;
constexpr double current_limit = 10.0;   // [A]: the bias is 7 A
constexpr double position_limit = 3e-4;  // [m]: 30 % of the 1 mm gap

#include "base_entries.inc"

namespace dynamics = spec::dynamics;
// Perturbations from the operating point: amplifier and eddy-lag states of
// order 1 (their units are the model's), circuit currents in A, z in m, dz/dt
// in m/s, V_ref in V, the external force in N, the controller's error in V
// (15000 V/m at 0.3 mm is 4.5 V).
namespace dynamics_inputs {
constexpr ambc_qemu_range actuator[] = {
    {5, -1.0, 1.0}, {2, -1.0, 1.0}, {2, -10.0, 10.0}, {1, -3e-4, 3e-4}, {1, -0.1, 0.1}};
constexpr ambc_qemu_range plant[] = {{5, -1.0, 1.0},   {2, -1.0, 1.0},    {1, -3e-4, 3e-4}, {1, -0.1, 0.1},
                                     {2, -10.0, 10.0}, {1, -100.0, 100.0}};
constexpr ambc_qemu_range controller[] = {{3, -1.0, 1.0}, {1, -4.5, 4.5}};
constexpr ambc_qemu_range commands[] = {{1, -10.0, 10.0}};
}  // namespace dynamics_inputs

struct ActuatorStep {
    template <typename T>
    static auto run(dynamics::actuator::State<T> x, const dynamics::actuator::Input<T>& u) {
        const auto y = dynamics::actuator::discrete::step<T>(x, u);
        return std::make_tuple(y, x);
    }
};
struct ActuatorOutput {
    template <typename T>
    static auto run(const dynamics::actuator::State<T>& x, const dynamics::actuator::Input<T>& u) {
        return dynamics::actuator::discrete::output<T>(x, u);
    }
};
struct PlantStep {
    template <typename T>
    static auto run(dynamics::plant::State<T> x, const dynamics::plant::Input<T>& u) {
        const auto y = dynamics::plant::discrete::step<T>(x, u);
        return std::make_tuple(y, x);
    }
};
struct PlantOutput {
    template <typename T>
    static auto run(const dynamics::plant::State<T>& x, const dynamics::plant::Input<T>& u) {
        return dynamics::plant::discrete::output<T>(x, u);
    }
};
struct ControllerStep {
    template <typename T>
    static auto run(dynamics::controller::State<T> x, const dynamics::controller::Error<T>& e) {
        const auto u = dynamics::controller::step<T>(x, e);
        return std::make_tuple(u, x);
    }
};
struct AmplifierCommands {
    template <typename T>
    static auto run(const dynamics::controller::Commands<T>& u) { return dynamics::controller::amplifier_commands<T>(u); }
};

AMBC_QEMU_CPP_ENTRY(thrust, ActuatorStep, "dynamics::actuator::discrete::step", dynamics_inputs::actuator, COUNTED)
AMBC_QEMU_CPP_ENTRY(thrust, ActuatorOutput, "dynamics::actuator::discrete::output", dynamics_inputs::actuator, COUNTED)
AMBC_QEMU_CPP_ENTRY(thrust, PlantStep, "dynamics::plant::discrete::step", dynamics_inputs::plant, COUNTED)
AMBC_QEMU_CPP_ENTRY(thrust, PlantOutput, "dynamics::plant::discrete::output", dynamics_inputs::plant, COUNTED)
AMBC_QEMU_CPP_ENTRY(thrust, ControllerStep, "dynamics::controller::step", dynamics_inputs::controller, COUNTED)
AMBC_QEMU_CPP_ENTRY(thrust, AmplifierCommands, "dynamics::controller::amplifier_commands", dynamics_inputs::commands,
                    COUNTED)

const ambc_qemu_entry* const entries[] = {
    AMBC_QEMU_BASE_LIST(AMBC_QEMU_SPEC)                   //
    AMBC_QEMU_CPP_LIST_ENTRY(thrust, ActuatorStep)        //
    AMBC_QEMU_CPP_LIST_ENTRY(thrust, ActuatorOutput)      //
    AMBC_QEMU_CPP_LIST_ENTRY(thrust, PlantStep)           //
    AMBC_QEMU_CPP_LIST_ENTRY(thrust, PlantOutput)         //
    AMBC_QEMU_CPP_LIST_ENTRY(thrust, ControllerStep)      //
    AMBC_QEMU_CPP_LIST_ENTRY(thrust, AmplifierCommands)};
}  // namespace ambc_qemu_thrust

extern "C" const ambc_qemu_entry* const* ambc_qemu_entries_thrust(unsigned* count) {
    *count = sizeof(ambc_qemu_thrust::entries) / sizeof(ambc_qemu_thrust::entries[0]);
    return ambc_qemu_thrust::entries;
}

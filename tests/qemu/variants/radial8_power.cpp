// The C++ variant of radial8_power: its base header and the power-optimal
// look-ups of radial8_power_power_optimal.hpp, plain (bicubic Hermite, to
// 400 N) and flux-limited (cubic Lagrange, to the capacity of each
// direction, 679-735 N). Requests reach beyond both, so that the clamps run.
#include "radial8_power/radial8_power_power_optimal.hpp"

#include "cpp_variant.hpp"

namespace ambc_qemu_radial8_power {
#define AMBC_QEMU_SPEC radial8_power
namespace spec = ambc::radial8_power;
constexpr double current_limit = 5.0;    // [A]
constexpr double position_limit = 3e-4;  // [m]: 30 % of the 1 mm gap

#include "base_entries.inc"

namespace power_inputs {
constexpr ambc_qemu_range optimal[] = {{spec::dof_count, -480.0, 480.0}};        // force_max 400 N
constexpr ambc_qemu_range flux_limited[] = {{spec::dof_count, -900.0, 900.0}};   // capacity 679-735 N
}  // namespace power_inputs

struct CurrentsOptimal {
    template <typename T>
    static auto run(const spec::Position<T>& f) { return spec::power_optimal::currents_optimal<T>(f); }
};
struct CoilCurrentsOptimal {
    template <typename T>
    static auto run(const spec::Position<T>& f) { return spec::power_optimal::coil_currents_optimal<T>(f); }
};
struct FluxLimitedCurrents {
    template <typename T>
    static auto run(const spec::Position<T>& f) { return spec::power_optimal::flux_limited::currents<T>(f); }
};
struct FluxLimitedCoilCurrents {
    template <typename T>
    static auto run(const spec::Position<T>& f) { return spec::power_optimal::flux_limited::coil_currents<T>(f); }
};
struct FluxLimitedCapacityToward {
    template <typename T>
    static auto run(const spec::Position<T>& f) { return spec::power_optimal::flux_limited::capacity_toward<T>(f); }
};

AMBC_QEMU_CPP_ENTRY(radial8_power, CurrentsOptimal, "power_optimal::currents_optimal", power_inputs::optimal, UNCOUNTED)
AMBC_QEMU_CPP_ENTRY(radial8_power, CoilCurrentsOptimal, "power_optimal::coil_currents_optimal", power_inputs::optimal,
                    UNCOUNTED)
AMBC_QEMU_CPP_ENTRY(radial8_power, FluxLimitedCurrents, "power_optimal::flux_limited::currents",
                    power_inputs::flux_limited, UNCOUNTED)
AMBC_QEMU_CPP_ENTRY(radial8_power, FluxLimitedCoilCurrents, "power_optimal::flux_limited::coil_currents",
                    power_inputs::flux_limited, UNCOUNTED)
AMBC_QEMU_CPP_ENTRY(radial8_power, FluxLimitedCapacityToward, "power_optimal::flux_limited::capacity_toward",
                    power_inputs::flux_limited, UNCOUNTED)

const ambc_qemu_entry* const entries[] = {
    AMBC_QEMU_BASE_LIST(AMBC_QEMU_SPEC)                                  //
    AMBC_QEMU_CPP_LIST_ENTRY(radial8_power, CurrentsOptimal)             //
    AMBC_QEMU_CPP_LIST_ENTRY(radial8_power, CoilCurrentsOptimal)         //
    AMBC_QEMU_CPP_LIST_ENTRY(radial8_power, FluxLimitedCurrents)         //
    AMBC_QEMU_CPP_LIST_ENTRY(radial8_power, FluxLimitedCoilCurrents)     //
    AMBC_QEMU_CPP_LIST_ENTRY(radial8_power, FluxLimitedCapacityToward)};
}  // namespace ambc_qemu_radial8_power

extern "C" const ambc_qemu_entry* const* ambc_qemu_entries_radial8_power(unsigned* count) {
    *count = sizeof(ambc_qemu_radial8_power::entries) / sizeof(ambc_qemu_radial8_power::entries[0]);
    return ambc_qemu_radial8_power::entries;
}

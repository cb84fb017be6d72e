// The entry points of a spec's bias bank <spec>_bias.hpp, for the C++
// variant of one spec, after base_entries.inc. Before including it, a variant
// source defines (beside what base_entries.inc needs)
//   constexpr double force_limit;       forces within the bank's capacity [N]
//   constexpr double saturating_limit;  forces well beyond it, for currents_saturating [N]
//   constexpr std::size_t fault_case;   a precomputed failure case (index into bias::cases)
// and after it lists AMBC_QEMU_BIAS_LIST(AMBC_QEMU_SPEC) in its table.

namespace bias_inputs {
constexpr ambc_qemu_range force[] = {{spec::dof_count, -force_limit, force_limit}};
constexpr ambc_qemu_range saturating[] = {{spec::dof_count, -saturating_limit, saturating_limit}};
}  // namespace bias_inputs

struct BiasCurrents {
    template <typename T>
    static auto run(const spec::Position<T>& f) { return spec::bias::currents<T>(f); }
};
// A coil failed: the case is found by its mask, as firmware switches cases.
struct BiasCurrentsAfterFault {
    template <typename T>
    static auto run(const spec::Position<T>& f) {
        spec::CoilCurrents<T> out{};
        const bool found = spec::bias::currents<T>(spec::bias::cases<T>[fault_case].failed, f, out);
        return std::make_tuple(found, out);
    }
};
struct BiasCurrentsSaturating {
    template <typename T>
    static auto run(const spec::Position<T>& f) { return spec::bias::currents_saturating<T>(f); }
};
struct BiasCurrentsSaturatingAfterFault {
    template <typename T>
    static auto run(const spec::Position<T>& f) {
        spec::CoilCurrents<T> out{};
        const bool found = spec::bias::currents_saturating<T>(spec::bias::cases<T>[fault_case].failed, f, out);
        return std::make_tuple(found, out);
    }
};
struct BiasSaturatedForce {
    template <typename T>
    static auto run(const spec::Position<T>& f) { return spec::bias::saturated_force<T>(fault_case, f); }
};

AMBC_QEMU_CPP_ENTRY(AMBC_QEMU_SPEC, BiasCurrents, "bias::currents", bias_inputs::force, COUNTED)
AMBC_QEMU_CPP_ENTRY(AMBC_QEMU_SPEC, BiasCurrentsAfterFault, "bias::currents(fault_mask)", bias_inputs::force, COUNTED)
AMBC_QEMU_CPP_ENTRY(AMBC_QEMU_SPEC, BiasCurrentsSaturating, "bias::currents_saturating", bias_inputs::saturating, UNCOUNTED)
AMBC_QEMU_CPP_ENTRY(AMBC_QEMU_SPEC, BiasCurrentsSaturatingAfterFault, "bias::currents_saturating(fault_mask)",
                    bias_inputs::saturating, UNCOUNTED)
AMBC_QEMU_CPP_ENTRY(AMBC_QEMU_SPEC, BiasSaturatedForce, "bias::saturated_force", bias_inputs::saturating, UNCOUNTED)

#define AMBC_QEMU_BIAS_LIST(Spec)                                \
    AMBC_QEMU_CPP_LIST_ENTRY(Spec, BiasCurrents)                 \
    AMBC_QEMU_CPP_LIST_ENTRY(Spec, BiasCurrentsAfterFault)       \
    AMBC_QEMU_CPP_LIST_ENTRY(Spec, BiasCurrentsSaturating)       \
    AMBC_QEMU_CPP_LIST_ENTRY(Spec, BiasCurrentsSaturatingAfterFault) \
    AMBC_QEMU_CPP_LIST_ENTRY(Spec, BiasSaturatedForce)

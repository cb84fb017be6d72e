// The entry points every spec's base header <spec>.hpp has, for the C++
// variant of one spec. Before including it, a variant source defines
//   AMBC_QEMU_SPEC                      the spec's name (an identifier)
//   namespace spec = ambc::<spec>;      the base header's namespace
//   constexpr double current_limit, position_limit;
// (independent and coil currents are drawn from [-current_limit, current_limit] A,
// each position coordinate from [-position_limit, position_limit] m or rad),
// and after it lists AMBC_QEMU_BASE_LIST(AMBC_QEMU_SPEC) in its table.

namespace base_inputs {
constexpr ambc_qemu_range position[] = {{spec::dof_count, -position_limit, position_limit}};
constexpr ambc_qemu_range currents[] = {{spec::current_count, -current_limit, current_limit}};
constexpr ambc_qemu_range coil_currents[] = {{spec::coil_count, -current_limit, current_limit}};
constexpr ambc_qemu_range currents_position[] = {{spec::current_count, -current_limit, current_limit},
                                                 {spec::dof_count, -position_limit, position_limit}};
}  // namespace base_inputs

struct Gaps {
    template <typename T>
    static auto run(const spec::Position<T>& q) { return spec::gaps<T>(q); }
};
struct PoleCurrents {
    template <typename T>
    static auto run(const spec::Currents<T>& i) { return spec::pole_currents<T>(i); }
};
struct CoilCurrents {
    template <typename T>
    static auto run(const spec::Currents<T>& i) { return spec::coil_currents<T>(i); }
};
struct IndependentCurrents {
    template <typename T>
    static auto run(const spec::CoilCurrents<T>& c) { return spec::independent_currents<T>(c); }
};
struct PoleCurrentsOfCoils {
    template <typename T>
    static auto run(const spec::CoilCurrents<T>& c) { return spec::pole_currents_of_coils<T>(c); }
};
struct Flux {
    template <typename T>
    static auto run(const spec::Currents<T>& i, const spec::Position<T>& q) { return spec::flux<T>(i, q); }
};
struct Energy {
    template <typename T>
    static auto run(const spec::Currents<T>& i, const spec::Position<T>& q) { return spec::energy<T>(i, q); }
};
struct Force {
    template <typename T>
    static auto run(const spec::Currents<T>& i, const spec::Position<T>& q) { return spec::force<T>(i, q); }
};
struct ForceCurrentJacobian {
    template <typename T>
    static auto run(const spec::Currents<T>& i, const spec::Position<T>& q) {
        return spec::force_current_jacobian<T>(i, q);
    }
};
struct ForcePositionJacobian {
    template <typename T>
    static auto run(const spec::Currents<T>& i, const spec::Position<T>& q) {
        return spec::force_position_jacobian<T>(i, q);
    }
};
struct ForceAndJacobians {
    template <typename T>
    static auto run(const spec::Currents<T>& i, const spec::Position<T>& q) {
        const auto all = spec::force_and_jacobians<T>(i, q);
        return std::make_tuple(all.force, all.current_jacobian, all.position_jacobian);
    }
};
struct ForceMatrices {
    template <typename T>
    static auto run(const spec::Position<T>& q) { return spec::force_matrices<T>(q); }
};

AMBC_QEMU_CPP_ENTRY(AMBC_QEMU_SPEC, Gaps, "gaps", base_inputs::position, COUNTED)
AMBC_QEMU_CPP_ENTRY(AMBC_QEMU_SPEC, PoleCurrents, "pole_currents", base_inputs::currents, COUNTED)
AMBC_QEMU_CPP_ENTRY(AMBC_QEMU_SPEC, CoilCurrents, "coil_currents", base_inputs::currents, COUNTED)
AMBC_QEMU_CPP_ENTRY(AMBC_QEMU_SPEC, IndependentCurrents, "independent_currents", base_inputs::coil_currents, COUNTED)
AMBC_QEMU_CPP_ENTRY(AMBC_QEMU_SPEC, PoleCurrentsOfCoils, "pole_currents_of_coils", base_inputs::coil_currents, COUNTED)
AMBC_QEMU_CPP_ENTRY(AMBC_QEMU_SPEC, Flux, "flux", base_inputs::currents_position, COUNTED)
AMBC_QEMU_CPP_ENTRY(AMBC_QEMU_SPEC, Energy, "energy", base_inputs::currents_position, COUNTED)
AMBC_QEMU_CPP_ENTRY(AMBC_QEMU_SPEC, Force, "force", base_inputs::currents_position, COUNTED)
AMBC_QEMU_CPP_ENTRY(AMBC_QEMU_SPEC, ForceCurrentJacobian, "force_current_jacobian", base_inputs::currents_position, COUNTED)
AMBC_QEMU_CPP_ENTRY(AMBC_QEMU_SPEC, ForcePositionJacobian, "force_position_jacobian", base_inputs::currents_position, COUNTED)
AMBC_QEMU_CPP_ENTRY(AMBC_QEMU_SPEC, ForceAndJacobians, "force_and_jacobians", base_inputs::currents_position, COUNTED)
AMBC_QEMU_CPP_ENTRY(AMBC_QEMU_SPEC, ForceMatrices, "force_matrices", base_inputs::position, COUNTED)

#define AMBC_QEMU_BASE_LIST(Spec)                          \
    AMBC_QEMU_CPP_LIST_ENTRY(Spec, Gaps)                   \
    AMBC_QEMU_CPP_LIST_ENTRY(Spec, PoleCurrents)           \
    AMBC_QEMU_CPP_LIST_ENTRY(Spec, CoilCurrents)           \
    AMBC_QEMU_CPP_LIST_ENTRY(Spec, IndependentCurrents)    \
    AMBC_QEMU_CPP_LIST_ENTRY(Spec, PoleCurrentsOfCoils)    \
    AMBC_QEMU_CPP_LIST_ENTRY(Spec, Flux)                   \
    AMBC_QEMU_CPP_LIST_ENTRY(Spec, Energy)                 \
    AMBC_QEMU_CPP_LIST_ENTRY(Spec, Force)                  \
    AMBC_QEMU_CPP_LIST_ENTRY(Spec, ForceCurrentJacobian)   \
    AMBC_QEMU_CPP_LIST_ENTRY(Spec, ForcePositionJacobian)  \
    AMBC_QEMU_CPP_LIST_ENTRY(Spec, ForceAndJacobians)      \
    AMBC_QEMU_CPP_LIST_ENTRY(Spec, ForceMatrices)

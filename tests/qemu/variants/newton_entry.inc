// solve_linearization() of a spec's bias bank (eq 69-73) for a failure case
// the bank does not hold, for the C++ variant of one spec, after
// bias_entries.inc. Before including it, a variant source defines
//   constexpr unsigned new_fault_bits;  the failed coils (a mask no case has)
// and after it lists AMBC_QEMU_NEWTON_LIST(AMBC_QEMU_SPEC) in its table.
// The start is the healthy case's W, each entry scaled by 1 + p with p drawn
// from [-1 %, 1 %] (the inputs), as a controller would start from the bank;
// the 24-odd products that scale it are part of the entry's cost (the
// iteration's is hundreds of times more). The tolerance is the compiler's in
// double; in float, 1e-4, above float's own floor on eq 27 for these banks
// (tests/roundtrip/bias_float_variant.cpp).

namespace newton_inputs {
constexpr ambc_qemu_range start[] = {{spec::bias::unknowns, -0.01, 0.01}};
}  // namespace newton_inputs

static_assert(spec::bias::case_index(spec::bias::fault_mask{static_cast<std::uint16_t>(new_fault_bits)}) < 0,
              "new_fault_bits must name a case the bank has not solved");

struct BiasSolveLinearization {
    template <typename T>
    static auto run(const std::array<std::array<T, spec::bias::w_columns>, spec::coil_count>& perturbation) {
        auto W = spec::bias::case_w<T>(spec::bias::cases<T>[0]);
        for (std::size_t s = 0; s < spec::coil_count; ++s)
            for (std::size_t a = 0; a < spec::bias::w_columns; ++a) W[s][a] *= T(1) + perturbation[s][a];
        const T tolerance = sizeof(T) == sizeof(float) ? T(1e-4) : T(5e-11);
        const int iterations = spec::bias::solve_linearization<T>(
            W, spec::bias::fault_mask{static_cast<std::uint16_t>(new_fault_bits)}, tolerance);
        return std::make_tuple(iterations, W);
    }
};

AMBC_QEMU_CPP_ENTRY(AMBC_QEMU_SPEC, BiasSolveLinearization, "bias::solve_linearization", newton_inputs::start, UNCOUNTED)

#define AMBC_QEMU_NEWTON_LIST(Spec) AMBC_QEMU_CPP_LIST_ENTRY(Spec, BiasSolveLinearization)

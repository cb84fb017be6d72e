// The C++ variant of radial16_series (16 poles wound in series pairs on 8
// coils, 0.6 mm gap) and its bias bank, with the eq 69-73 Newton for coil 5
// failed, a case the bank does not hold.
#include "radial16_series/radial16_series_bias.hpp"

#include "cpp_variant.hpp"

namespace ambc_qemu_radial16_series {
#define AMBC_QEMU_SPEC radial16_series
namespace spec = ambc::radial16_series;
constexpr double current_limit = 7.0;      // [A]: the bank's bias is 3.3 A
constexpr double position_limit = 1.8e-4;  // [m]: 30 % of the gap
constexpr double force_limit = 430.0;      // [N]: the healthy capacity is 441 N
constexpr double saturating_limit = 1200.0;
constexpr std::size_t fault_case = 2;      // coils 1 and 2 failed (mask 3)
constexpr unsigned new_fault_bits = 1u << 4;  // coil 5

#include "base_entries.inc"
#include "bias_entries.inc"
#include "newton_entry.inc"

const ambc_qemu_entry* const entries[] = {AMBC_QEMU_BASE_LIST(AMBC_QEMU_SPEC) AMBC_QEMU_BIAS_LIST(AMBC_QEMU_SPEC)
                                              AMBC_QEMU_NEWTON_LIST(AMBC_QEMU_SPEC)};
}  // namespace ambc_qemu_radial16_series

extern "C" const ambc_qemu_entry* const* ambc_qemu_entries_radial16_series(unsigned* count) {
    *count = sizeof(ambc_qemu_radial16_series::entries) / sizeof(ambc_qemu_radial16_series::entries[0]);
    return ambc_qemu_radial16_series::entries;
}

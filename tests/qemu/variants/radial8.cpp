// The C++ variant of radial8 (8 poles, 8 coils; bias paper Example 2) and its
// bias bank: every entry point of generated/radial8/radial8.hpp and
// radial8_bias.hpp, and the eq 69-73 Newton for coils 2 and 5 failed, a case
// the bank does not hold.
#include "radial8/radial8_bias.hpp"

#include "cpp_variant.hpp"

namespace ambc_qemu_radial8 {
#define AMBC_QEMU_SPEC radial8
namespace spec = ambc::radial8;
constexpr double current_limit = 5.0;      // [A]: the bank's bias is 2.4 A
constexpr double position_limit = 3e-4;    // [m]: 30 % of the 1 mm gap
constexpr double force_limit = 560.0;      // [N]: the healthy capacity is 563 N
constexpr double saturating_limit = 1500.0;
constexpr std::size_t fault_case = 1;      // coil 8 failed (mask 128)
constexpr unsigned new_fault_bits = (1u << 1) | (1u << 4);  // coils 2 and 5

#include "base_entries.inc"
#include "bias_entries.inc"
#include "newton_entry.inc"

const ambc_qemu_entry* const entries[] = {AMBC_QEMU_BASE_LIST(AMBC_QEMU_SPEC) AMBC_QEMU_BIAS_LIST(AMBC_QEMU_SPEC)
                                              AMBC_QEMU_NEWTON_LIST(AMBC_QEMU_SPEC)};
}  // namespace ambc_qemu_radial8

extern "C" const ambc_qemu_entry* const* ambc_qemu_entries_radial8(unsigned* count) {
    *count = sizeof(ambc_qemu_radial8::entries) / sizeof(ambc_qemu_radial8::entries[0]);
    return ambc_qemu_radial8::entries;
}

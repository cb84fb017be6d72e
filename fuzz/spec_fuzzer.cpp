// libFuzzer target: any bytes as a spec. The front end may reject them, but
// only with a SpecError; anything else (a crash, a sanitizer report, another
// exception type) is a bug, and each one found becomes a tests/bad/ case.
// Small accepted specs also go through derivation and the model header's
// emission, so the stages after the reader see odd-but-valid IR too (not the
// solvers: generate_files wants a whole compilation, and solving is too slow
// for a fuzzer's rate), and the plan of a spec's outputs is made.
#include <cstddef>
#include <cstdint>
#include <string>

#include "emit/targets/header_emitter.hpp"
#include "emit/io/output_plan.hpp"
#include "ir/diagnostics.hpp"
#include "model/magnetic_model.hpp"
#include "pipeline.hpp"
#include "solve/nominal.hpp"
#include "frontend/spec_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        auto actuator = ambc::spec::read_spec_text(text, "fuzz.yaml");
        (void)ambc::emit::output_files(actuator);
        // Derivation cost grows with the pole count; large ones only slow the search.
        if (actuator.poles.size() <= 8 && actuator.dofs.size() <= 3) {
            const auto model = ambc::model::derive(actuator);
            const auto nominal = ambc::derive_checked_nominal(model);
            (void)ambc::emit::emit_header(model, nominal);
        }
    } catch (const ambc::SpecError&) {
        // rejected with a diagnostic: the expected outcome for most inputs
    }
    return 0;
}

/* The firmware test harness's one shared contract: the table of entry points.
 *
 * An entry point is one function of a generated output (radial8's force(),
 * its bias bank's currents_saturating(), ...) called as
 *   call(const real* inputs, real* outputs)
 * in one real type. A *variant* is one implementation of a spec's entry
 * points: "c++" wraps the generated C++ headers (the .cpp files of tests/qemu/variants);
 * a C back end adds its own variant source (e.g. variants/radial8_c.c) that
 * registers the same (spec, entry) names with variant "c", and the harness
 * then compares it with the host, with the target and with the C++ variant,
 * bit for bit, with no change to the harness.
 *
 * Every variant source NAME.c or NAME.cpp in tests/qemu/variants/ defines
 *   const struct ambc_qemu_entry* const* ambc_qemu_entries_NAME(unsigned* count);
 * (C linkage), returning its entries; the build writes the registry that
 * calls each (tests/qemu/registry.c.in). The same source is compiled for the
 * host (ambc_qemu_host) and for every Cortex-M target (tests/qemu/firmware).
 *
 * C89 and C++ both: this header is all the harness asks of a variant. */
#ifndef AMBC_QEMU_H
#define AMBC_QEMU_H

#ifdef __cplusplus
extern "C" {
#endif

/* A run of `count` consecutive inputs drawn uniformly from [lo, hi]; an
 * entry's runs add up to its input_count. */
struct ambc_qemu_range {
    unsigned count;
    double lo;
    double hi;
};

struct ambc_qemu_entry {
    const char* spec;     /* "radial8" */
    const char* entry;    /* "force", "bias::currents_saturating", ...: the same for every variant */
    const char* variant;  /* "c++", "c", ... */
    unsigned real_size;   /* sizeof(float) or sizeof(double) */
    unsigned input_count;
    unsigned output_count;
    /* Where its inputs are drawn from. Null: the same as another variant of
     * this (spec, entry) (every variant of an entry runs on the same inputs;
     * the host refuses variants whose ranges differ). */
    const struct ambc_qemu_range* ranges;
    unsigned range_count;
    void (*call)(const void* inputs, void* outputs);
    /* The linker name of `call`, so that bench/ can link it alone and size it. */
    const char* symbol;
    /* Host only (null on a target, or where no count exists): the + - * /
     * done by one call on these inputs, counted with bench/flop_count.hpp. */
    unsigned long (*operations)(const double* inputs);
};

/* The registry the build writes (tests/qemu/registry.c.in): the variant
 * sources linked into this program, by file name. */
struct ambc_qemu_variant_file {
    const char* name;
    const struct ambc_qemu_entry* const* (*entries)(unsigned* count);
};
extern const struct ambc_qemu_variant_file ambc_qemu_variant_files[];
extern const unsigned ambc_qemu_variant_file_count;

/* An entry of no work: its cost is what every cost figure is net of. */
void ambc_qemu_empty(const void* inputs, void* outputs);

#ifdef __cplusplus
}
#endif

#endif

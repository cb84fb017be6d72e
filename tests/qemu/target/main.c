/* The test firmware: reads the host's inputs through semihosting, runs
 * every entry point it has on them, and writes the results (and, asked for,
 * each entry's instruction count and stack) back for the host to compare.
 *
 * Command line (qemu-system-arm -semihosting-config arg=...):
 *   results <inputs> <outputs>
 *   cost <inputs> <outputs> <budget> <samples>
 * "cost" (under -icount shift=0) also measures, for each of the first
 * <samples> inputs of an entry, n calls against n empty calls, n = <budget>
 * instructions' worth of calls but 200 to 1000, and paints the stack around
 * one call. Nothing is printed unless something is wrong. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <stddef.h>
#include <string.h>

#include "ambc_qemu.h"
#include "ambc_qemu_files.h"
#include "firmware.h"

#ifndef AMBC_STACK_PROBE_BYTES
#define AMBC_STACK_PROBE_BYTES 32768u
#endif

static void fail(const char* what, const char* detail) {
    fprintf(stderr, "firmware: %s%s%s\n", what, detail[0] ? ": " : "", detail);
    ambc_exit(1);
}

/* newlib's (libgloss's) break: the end of the heap malloc has taken. */
extern void* _sbrk(ptrdiff_t increment);

static FILE* input;
static FILE* output;

static uint32_t read_u32(void) {
    unsigned char b[4];
    if (fread(b, 1, 4, input) != 4) fail("inputs truncated", "");
    return (uint32_t)b[0] | (uint32_t)b[1] << 8 | (uint32_t)b[2] << 16 | (uint32_t)b[3] << 24;
}
static void write_bytes(const void* data, size_t size) {
    if (fwrite(data, 1, size, output) != size) fail("cannot write the outputs", "");
}
static void write_u32(uint32_t v) { write_bytes(&v, 4); }
static void write_u64(uint64_t v) { write_bytes(&v, 8); }
static void write_name(const struct ambc_qemu_entry* e) {
    const size_t spec = strlen(e->spec), entry = strlen(e->entry), variant = strlen(e->variant);
    write_u32((uint32_t)(spec + entry + variant + 2));
    write_bytes(e->spec, spec);
    write_bytes("\t", 1);
    write_bytes(e->entry, entry);
    write_bytes("\t", 1);
    write_bytes(e->variant, variant);
}

static int same_entry(const struct ambc_qemu_entry* e, const char* name, uint32_t real_size) {
    const size_t spec = strlen(e->spec);
    return e->real_size == real_size && strncmp(name, e->spec, spec) == 0 && name[spec] == '\t' &&
           strcmp(name + spec + 1, e->entry) == 0;
}

/* Ticks of `repetitions` calls of fn; the loop is the same for every fn. */
__attribute__((noinline)) static uint64_t time_calls(void (*fn)(const void*, void*), const void* in, void* out,
                                                     uint32_t repetitions) {
    const uint64_t start = ambc_counter_ticks();
    for (uint32_t i = 0; i < repetitions; ++i) fn(in, out);
    return ambc_counter_ticks() - start;
}

static uint32_t stack_of_call(void (*fn)(const void*, void*), const void* in, void* out) {
    uint32_t here = 0;
    /* Paint no lower than the heap's end: on a 64 KiB part the two are close. */
    uintptr_t bottom = ((uintptr_t)&here - AMBC_STACK_PROBE_BYTES) & ~(uintptr_t)7;
    const uintptr_t heap_end = ((uintptr_t)_sbrk(0) + 263u) & ~(uintptr_t)7;
    if (bottom < heap_end) bottom = heap_end;
    uint32_t* low = (uint32_t*)bottom;
    const uintptr_t sp = ambc_stack_probe(fn, in, out, low);
    const uint32_t* word = low;
    while ((uintptr_t)word < sp && *word == AMBC_STACK_PAINT) ++word;
    if (word == low) fail("a call used more stack than the probe paints", "");
    return (uint32_t)(sp - (uintptr_t)word);
}

static uint64_t instructions_per_tick;

static void calibrate(void) {
    /* Two runs of a loop of known length: their difference is 2 (n2 - n1)
     * instructions, whatever the call and the reads of the counter cost. */
    const uint32_t n1 = 1000, n2 = 10001000;
    uint64_t t[2];
    for (int k = 0; k < 2; ++k) {
        const uint64_t start = ambc_counter_ticks();
        ambc_known_instructions(k == 0 ? n1 : n2);
        t[k] = ambc_counter_ticks() - start;
    }
    write_u32(AMBC_QEMU_RECORD_CALIBRATION);
    write_u32(0);
    write_u32(0);
    write_u64(2ull * (n2 - n1));
    write_u64(t[1] - t[0]);
    instructions_per_tick = 2ull * (n2 - n1) / (t[1] - t[0]);
}

int main(void) {
    static char line[1024];
    if (ambc_command_line(line, (int)sizeof line) < 0) fail("no semihosting command line", "");
    char* words[6] = {0};
    int count = 0;
    for (char* w = strtok(line, " "); w && count < 6; w = strtok(0, " ")) words[count++] = w;
    const int cost = count == 5 && strcmp(words[0], "cost") == 0;
    if (!cost && !(count == 3 && strcmp(words[0], "results") == 0))
        fail("usage: results <inputs> <outputs> | cost <inputs> <outputs> <budget> <samples>", "");
    const uint64_t budget = cost ? strtoull(words[3], 0, 10) : 0;
    const uint32_t cost_samples = cost ? (uint32_t)strtoul(words[4], 0, 10) : 0;

    input = fopen(words[1], "rb");
    if (!input) fail("cannot open", words[1]);
    output = fopen(words[2], "wb");
    if (!output) fail("cannot open", words[2]);
    char magic[8];
    if (fread(magic, 1, 8, input) != 8 || memcmp(magic, AMBC_QEMU_INPUT_MAGIC, 8) != 0) fail("not an input file", words[1]);
    write_bytes(AMBC_QEMU_OUTPUT_MAGIC, 8);
    if (cost) {
        ambc_counter_start();
        calibrate();
    }

    const uint32_t records = read_u32();
    for (uint32_t r = 0; r < records; ++r) {
        static char name[256];
        const uint32_t length = read_u32();
        if (length >= sizeof name || fread(name, 1, length, input) != length) fail("bad record name", "");
        name[length] = 0;
        const uint32_t real_size = read_u32(), input_count = read_u32(), samples = read_u32();
        unsigned char* inputs = malloc((size_t)samples * input_count * real_size + 1);
        if (!inputs) fail("out of memory for", name);
        if (fread(inputs, real_size, (size_t)samples * input_count, input) != (size_t)samples * input_count)
            fail("inputs truncated in", name);
        for (unsigned f = 0; f < ambc_qemu_variant_file_count; ++f) {
            unsigned n = 0;
            const struct ambc_qemu_entry* const* entries = ambc_qemu_variant_files[f].entries(&n);
            for (unsigned k = 0; k < n; ++k) {
                const struct ambc_qemu_entry* e = entries[k];
                if (!same_entry(e, name, real_size)) continue;
                if (e->input_count != input_count) fail("input count differs from the host's for", name);
                const size_t in_step = (size_t)input_count * real_size, out_step = (size_t)e->output_count * real_size;
                /* One sample's outputs at a time: lm3s6965evb has 64 KiB of RAM. */
                unsigned char* outputs = malloc(out_step + 1);
                if (!outputs) fail("out of memory for", name);
                write_u32(AMBC_QEMU_RECORD_RESULTS);
                write_name(e);
                write_u32(real_size);
                write_u32(e->output_count);
                write_u32(samples);
                for (uint32_t s = 0; s < samples; ++s) {
                    e->call(inputs + s * in_step, outputs);
                    write_bytes(outputs, out_step);
                }
                if (cost) {
                    const uint32_t measured = samples < cost_samples ? samples : cost_samples;
                    write_u32(AMBC_QEMU_RECORD_COST);
                    write_name(e);
                    write_u32(real_size);
                    write_u32(measured);
                    for (uint32_t s = 0; s < measured; ++s) {
                        const void* in = inputs + s * in_step;
                        /* As many calls as the budget allows, but at least 200: two
                         * readings are each within a tick (40 instructions) of the
                         * truth, so 200 calls put a call's count within 0.4 of it, and
                         * the integer nearest is exact. */
                        const uint64_t once = time_calls(e->call, in, outputs, 1) * instructions_per_tick + 1;
                        uint64_t repetitions = budget / once;
                        if (repetitions < 200) repetitions = 200;
                        if (repetitions > 1000) repetitions = 1000;
                        write_u32((uint32_t)repetitions);
                        write_u64(time_calls(e->call, in, outputs, (uint32_t)repetitions));
                        write_u64(time_calls(ambc_qemu_empty, in, outputs, (uint32_t)repetitions));
                        write_u32(stack_of_call(e->call, in, outputs));
                    }
                }
                free(outputs);
            }
        }
        free(inputs);
    }
    if (fclose(output) != 0) fail("cannot write the outputs", "");
    fclose(input);
    return 0;
}

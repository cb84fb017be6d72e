// The host side of the firmware test (tests/qemu): the same variant sources
// the firmware runs, built for this machine, which
//   inputs   draws every entry point's inputs and writes them for the firmware;
//   compare  runs the host build on them and compares the firmware's results
//            with it (bit for bit, or within the fused multiply-add bounds), and
//            every variant of an entry with every other, bit for bit;
//   costs    turns the firmware's cost records, the sizes bench/ measured and
//            the operation counts into the cost table (markdown and JSON).
// Exit status 0 when everything holds, 1 otherwise, 2 for bad usage.
#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "ambc_qemu.h"
#include "ambc_qemu_files.h"

namespace {

struct Registered {
    std::string file;  // variant source, without extension
    const ambc_qemu_entry* entry;
};

std::string key(const ambc_qemu_entry& e) { return std::string(e.spec) + "\t" + e.entry; }
std::string full_name(const ambc_qemu_entry& e) { return key(e) + "\t" + e.variant; }
std::string shown(std::string name) {
    std::replace(name.begin(), name.end(), '\t', ' ');
    return name;
}

std::vector<Registered> registry() {
    std::vector<Registered> all;
    for (unsigned f = 0; f < ambc_qemu_variant_file_count; ++f) {
        unsigned n = 0;
        const auto* entries = ambc_qemu_variant_files[f].entries(&n);
        for (unsigned k = 0; k < n; ++k) all.push_back({ambc_qemu_variant_files[f].name, entries[k]});
    }
    return all;
}

[[noreturn]] void usage_error(const std::string& what) {
    std::cerr << "ambc_qemu_host: " << what << "\n"
              << "usage: ambc_qemu_host inputs <float|double|float,double> <samples> <out>\n"
              << "       ambc_qemu_host compare <inputs> <results> <variant files,...> exact|fma\n"
              << "       ambc_qemu_host symbols\n"
              << "       ambc_qemu_host selftest <directory>\n"
              << "       ambc_qemu_host costs <table.md> <table.json> <inputs> <compiler> <label|core|real|results|sizes|call graphs>...\n";
    std::exit(2);
}

// Every variant of an entry point must agree on what it takes: the host
// draws one set of inputs per (spec, entry, real type) for all of them.
const ambc_qemu_entry* input_source(const std::vector<Registered>& all, const std::string& k, unsigned real_size,
                                    bool& consistent) {
    const ambc_qemu_entry* source = nullptr;
    for (const auto& r : all) {
        const auto& e = *r.entry;
        if (key(e) != k || e.real_size != real_size || !e.ranges) continue;
        if (!source) {
            source = &e;
            continue;
        }
        bool same = e.input_count == source->input_count && e.range_count == source->range_count;
        for (unsigned i = 0; same && i < e.range_count; ++i)
            same = e.ranges[i].count == source->ranges[i].count && e.ranges[i].lo == source->ranges[i].lo &&
                   e.ranges[i].hi == source->ranges[i].hi;
        if (!same) {
            std::cerr << "error: variants " << source->variant << " and " << e.variant << " of " << shown(k)
                      << " draw their inputs differently\n";
            consistent = false;
        }
    }
    for (const auto& r : all) {
        const auto& e = *r.entry;
        if (key(e) == k && e.real_size == real_size && source && e.input_count != source->input_count) {
            std::cerr << "error: " << shown(full_name(e)) << " takes " << e.input_count << " inputs, "
                      << source->variant << " " << source->input_count << "\n";
            consistent = false;
        }
    }
    if (!source) {
        std::cerr << "error: no variant of " << shown(k) << " says where its inputs come from\n";
        consistent = false;
    } else {
        unsigned total = 0;
        for (unsigned i = 0; i < source->range_count; ++i) total += source->ranges[i].count;
        if (total != source->input_count) {
            std::cerr << "error: the ranges of " << shown(full_name(*source)) << " cover " << total << " of its "
                      << source->input_count << " inputs\n";
            consistent = false;
        }
    }
    return source;
}

// splitmix64, seeded by the entry's name alone: the same inputs on every
// machine and run, and in float the float nearest each double input.
std::uint64_t splitmix(std::uint64_t& state) {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}
std::uint64_t fnv1a(const std::string& s) {
    std::uint64_t h = 0xCBF29CE484222325ull;
    for (unsigned char c : s) h = (h ^ c) * 0x100000001B3ull;
    return h;
}

// The last sample is all zeros (the operating point, a zero request: where
// a look-up's angle and a clamp's direction are degenerate); the others are
// uniform in the entry's ranges.
std::vector<double> draw(const ambc_qemu_entry& e, unsigned samples) {
    std::uint64_t state = fnv1a(key(e));
    std::vector<double> values;
    for (unsigned s = 0; s + 1 < samples; ++s)
        for (unsigned r = 0; r < e.range_count; ++r)
            for (unsigned i = 0; i < e.ranges[r].count; ++i) {
                const double u = static_cast<double>(splitmix(state) >> 11) * 0x1p-53;
                values.push_back(e.ranges[r].lo + (e.ranges[r].hi - e.ranges[r].lo) * u);
            }
    values.resize(static_cast<std::size_t>(samples) * e.input_count, 0.0);
    return values;
}

void put_u32(std::string& out, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFFu));
}

struct Reader {
    std::string data;
    std::size_t at = 0;
    bool ok = true;
    bool done() const { return at >= data.size(); }
    template <typename U>
    U get() {
        U v{};
        if (at + sizeof(U) > data.size()) {
            ok = false;
            at = data.size();
            return v;
        }
        std::memcpy(&v, data.data() + at, sizeof(U));
        at += sizeof(U);
        return v;
    }
    std::string bytes(std::size_t n) {
        if (at + n > data.size()) {
            ok = false;
            at = data.size();
            return {};
        }
        std::string s = data.substr(at, n);
        at += n;
        return s;
    }
};

std::optional<std::string> slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return std::nullopt;
    return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string with_real(const std::string& name, unsigned real_size) {
    return name + (real_size == sizeof(float) ? "\tfloat" : "\tdouble");
}

struct InputRecord {
    unsigned real_size = 0, input_count = 0, samples = 0;
    std::string values;  // raw reals
};

std::map<std::string, InputRecord> read_inputs(const std::string& path) {
    const auto data = slurp(path);
    if (!data || data->compare(0, 8, AMBC_QEMU_INPUT_MAGIC) != 0) usage_error("not an input file: " + path);
    Reader r{*data, 8};
    std::map<std::string, InputRecord> records;
    const auto count = r.get<std::uint32_t>();
    for (std::uint32_t i = 0; i < count && r.ok; ++i) {
        const std::string name = r.bytes(r.get<std::uint32_t>());
        InputRecord rec;
        rec.real_size = r.get<std::uint32_t>();
        rec.input_count = r.get<std::uint32_t>();
        rec.samples = r.get<std::uint32_t>();
        rec.values = r.bytes(static_cast<std::size_t>(rec.real_size) * rec.input_count * rec.samples);
        records[with_real(name, rec.real_size)] = rec;
    }
    if (!r.ok) usage_error("truncated input file: " + path);
    return records;
}

struct CostSample {
    std::uint32_t repetitions = 0;
    std::uint64_t ticks = 0, empty_ticks = 0;
    std::uint32_t stack = 0;
};
struct Outputs {
    std::map<std::string, std::tuple<unsigned, unsigned, unsigned, std::string>> results;  // name -> real, outputs, samples, values
    std::map<std::string, std::vector<CostSample>> costs;
    std::uint64_t calibration_instructions = 0, calibration_ticks = 0;
};

std::optional<Outputs> read_outputs(const std::string& path) {
    const auto data = slurp(path);
    if (!data || data->compare(0, 8, AMBC_QEMU_OUTPUT_MAGIC) != 0) {
        std::cerr << "error: " << path << " is not a results file (did the firmware run?)\n";
        return std::nullopt;
    }
    Reader r{*data, 8};
    Outputs out;
    while (!r.done() && r.ok) {
        const auto kind = r.get<std::uint32_t>();
        const std::string name = r.bytes(r.get<std::uint32_t>());
        const auto real_size = r.get<std::uint32_t>();
        if (kind == AMBC_QEMU_RECORD_RESULTS) {
            const auto outputs = r.get<std::uint32_t>(), samples = r.get<std::uint32_t>();
            out.results[with_real(name, real_size)] = {real_size, outputs, samples,
                                                       r.bytes(static_cast<std::size_t>(real_size) * outputs * samples)};
        } else if (kind == AMBC_QEMU_RECORD_COST) {
            std::vector<CostSample> s(r.get<std::uint32_t>());
            for (auto& c : s) {
                c.repetitions = r.get<std::uint32_t>();
                c.ticks = r.get<std::uint64_t>();
                c.empty_ticks = r.get<std::uint64_t>();
                c.stack = r.get<std::uint32_t>();
            }
            out.costs[with_real(name, real_size)] = s;
        } else if (kind == AMBC_QEMU_RECORD_CALIBRATION) {
            out.calibration_instructions = r.get<std::uint64_t>();
            out.calibration_ticks = r.get<std::uint64_t>();
        } else {
            r.ok = false;
        }
    }
    if (!r.ok) {
        std::cerr << "error: " << path << " is truncated or malformed\n";
        return std::nullopt;
    }
    return out;
}

// ---- inputs ----------------------------------------------------------------

int write_inputs(const std::vector<unsigned>& real_sizes, unsigned samples, const std::string& path) {
    const auto all = registry();
    bool consistent = true;
    std::string records;
    std::uint32_t count = 0;
    for (unsigned real_size : real_sizes) {
        std::set<std::string> keys;
        for (const auto& r : all)
            if (r.entry->real_size == real_size) keys.insert(key(*r.entry));
        for (const auto& k : keys) {
            const auto* source = input_source(all, k, real_size, consistent);
            if (!source) continue;
            ++count;
            put_u32(records, static_cast<std::uint32_t>(k.size()));
            records += k;
            put_u32(records, real_size);
            put_u32(records, source->input_count);
            put_u32(records, samples);
            for (double v : draw(*source, samples)) {
                if (real_size == sizeof(float)) {
                    const float f = static_cast<float>(v);
                    records.append(reinterpret_cast<const char*>(&f), sizeof f);
                } else {
                    records.append(reinterpret_cast<const char*>(&v), sizeof v);
                }
            }
        }
    }
    if (!consistent) return 1;
    std::string out = AMBC_QEMU_INPUT_MAGIC;
    put_u32(out, count);
    std::ofstream file(path, std::ios::binary);
    file << out << records;
    return file.good() ? 0 : 1;
}

// ---- compare ---------------------------------------------------------------

// Distance in representable numbers (0: the same bits, 1: neighbours), and the
// difference in units in the last place of the largest magnitude among an
// output's values (what a fused multiply-add moves, whatever cancels).
template <typename T>
std::int64_t ordered(T v) {
    using Bits = std::conditional_t<sizeof(T) == 4, std::int32_t, std::int64_t>;
    Bits b;
    std::memcpy(&b, &v, sizeof b);
    return b < 0 ? static_cast<std::int64_t>(std::numeric_limits<Bits>::min()) - b : static_cast<std::int64_t>(b);
}

struct Difference {
    std::uint64_t differing = 0, values = 0;
    std::uint64_t max_ulps = 0;      // elementwise
    double max_scaled_ulps = 0.0;    // in ulps of the sample's largest |value|
    bool non_finite_mismatch = false;
};

template <typename T>
Difference difference(const std::string& a, const std::string& b, unsigned outputs, unsigned samples) {
    Difference d;
    const auto* x = reinterpret_cast<const T*>(a.data());
    const auto* y = reinterpret_cast<const T*>(b.data());
    for (unsigned s = 0; s < samples; ++s) {
        T largest = T(0);
        for (unsigned o = 0; o < outputs; ++o)
            if (std::isfinite(y[s * outputs + o])) largest = std::max(largest, std::abs(y[s * outputs + o]));
        const T spacing = largest > T(0) ? std::nextafter(largest, std::numeric_limits<T>::infinity()) - largest
                                         : std::numeric_limits<T>::denorm_min();
        for (unsigned o = 0; o < outputs; ++o) {
            const T u = x[s * outputs + o], v = y[s * outputs + o];
            ++d.values;
            if (std::memcmp(&u, &v, sizeof(T)) == 0) continue;
            ++d.differing;
            if (!std::isfinite(u) || !std::isfinite(v)) {
                d.non_finite_mismatch = true;
                continue;
            }
            const auto ulps = static_cast<std::uint64_t>(std::llabs(ordered(u) - ordered(v)));
            d.max_ulps = std::max(d.max_ulps, ulps);
            d.max_scaled_ulps = std::max(d.max_scaled_ulps, static_cast<double>(std::abs(u - v) / spacing));
        }
    }
    return d;
}

std::string host_results(const ambc_qemu_entry& e, const InputRecord& in) {
    std::string out(static_cast<std::size_t>(e.real_size) * e.output_count * in.samples, '\0');
    for (unsigned s = 0; s < in.samples; ++s)
        e.call(in.values.data() + static_cast<std::size_t>(s) * e.input_count * e.real_size,
               out.data() + static_cast<std::size_t>(s) * e.output_count * e.real_size);
    return out;
}

std::vector<std::string> split(const std::string& s, char c) {
    std::vector<std::string> parts;
    std::stringstream in(s);
    for (std::string p; std::getline(in, p, c);)
        if (!p.empty()) parts.push_back(p);
    return parts;
}

// With fused multiply-adds the firmware's result is a different rounding of
// the same arithmetic: how far apart may it be, in units in the last place of
// the largest magnitude among one call's outputs (defined below).
double fma_bound(const ambc_qemu_entry& e);

int compare(const std::string& inputs_path, const std::string& results_path, const std::string& files, bool exact) {
    const auto inputs = read_inputs(inputs_path);
    const auto target = read_outputs(results_path);
    if (!target) return 1;
    const auto wanted = split(files, ',');
    const auto all = registry();
    int failures = 0;
    std::size_t compared = 0;
    for (const auto& r : all) {
        if (std::find(wanted.begin(), wanted.end(), r.file) == wanted.end()) continue;
        const auto& e = *r.entry;
        const auto in = inputs.find(with_real(key(e), e.real_size));
        if (in == inputs.end()) continue;
        const std::string name = with_real(full_name(e), e.real_size);
        const auto found = target->results.find(name);
        if (found == target->results.end()) {
            std::cerr << "FAIL " << shown(name) << ": the firmware wrote no results\n";
            ++failures;
            continue;
        }
        const auto& [real_size, outputs, samples, values] = found->second;
        if (outputs != e.output_count || samples != in->second.samples) {
            std::cerr << "FAIL " << shown(name) << ": " << outputs << " outputs x " << samples << " samples, the host has "
                      << e.output_count << " x " << in->second.samples << "\n";
            ++failures;
            continue;
        }
        const std::string host = host_results(e, in->second);
        // Every variant of an entry computes the same bits on the host (a C
        // back end's and the C++ headers' alike); with this ELF's equal to the
        // host's bit for bit, so are their firmware builds without contraction.
        for (const auto& other : all)
            if (other.entry != r.entry && key(*other.entry) == key(e) && other.entry->real_size == e.real_size &&
                host_results(*other.entry, in->second) != host) {
                std::cerr << "FAIL " << shown(name) << ": variant " << other.entry->variant
                          << " computes other bits on the host\n";
                ++failures;
            }
        ++compared;
        const Difference d = real_size == sizeof(float) ? difference<float>(values, host, outputs, samples)
                                                        : difference<double>(values, host, outputs, samples);
        const double bound = fma_bound(e);
        const bool ok = exact ? d.differing == 0 : !d.non_finite_mismatch && d.max_scaled_ulps <= bound;
        if (!ok) ++failures;
        if (!ok || (!exact && d.differing > 0))
            std::printf("%s %s: %" PRIu64 " of %" PRIu64 " values differ, at most %" PRIu64
                        " ulp apart, %.3g ulp of the largest output%s%s\n",
                        ok ? "    " : "FAIL", shown(name).c_str(), d.differing, d.values, d.max_ulps, d.max_scaled_ulps,
                        exact ? " (bit-identical required)" : "", d.non_finite_mismatch ? ", a NaN or inf differs" : "");
    }
    if (compared == 0) {
        std::cerr << "FAIL: nothing of " << files << " compared (no inputs for its real type?)\n";
        return 1;
    }
    std::printf("%s: %zu entry points of %s compared %s, %d failed\n", results_path.c_str(), compared, files.c_str(),
                exact ? "bit for bit" : "within the fused multiply-add bounds", failures);
    return failures == 0 ? 0 : 1;
}

double fma_bound(const ambc_qemu_entry& e) {
    // Measured by this test on its inputs (33 per entry, float and double, on
    // M4F and M7; docs/firmware.md has the table), rounded up to a power of
    // two. A force is a sum of squares that nearly cancel (opposed poles), so
    // its error is a few ulp of the terms and tens of ulp of the result; the
    // plant's output F_z = C x + D u cancels the same way.
    static const std::map<std::string, double> bounds = {
        {"force", 64.0},
        {"dynamics::plant::discrete::output", 64.0},
        {"dynamics::actuator::discrete::step", 16.0},
        {"dynamics::plant::discrete::step", 16.0},
        {"force_and_jacobians", 8.0},
        {"force_current_jacobian", 8.0},
        {"force_matrices", 8.0},
        {"power_optimal::flux_limited::currents", 8.0},
    };
    const auto found = bounds.find(e.entry);
    return found != bounds.end() ? found->second : 4.0;
}


// ---- costs -----------------------------------------------------------------

// The static stack of a call: its frame plus its deepest callee's, from GCC's
// -fcallgraph-info=su files (VCG: a node per function with "N bytes (static)"
// in its label, an edge per call). A callee with no figure (libgcc's
// soft-float, libm) leaves the sum a lower bound.
struct CallGraph {
    std::map<std::string, long> frame;  // title -> bytes; -1: no figure
    std::multimap<std::string, std::string> calls;

    void read(const std::string& path) {
        std::ifstream in(path);
        for (std::string line; std::getline(in, line);) {
            const auto field = [&line](const std::string& name) -> std::string {
                const auto at = line.find(name + ": \"");
                if (at == std::string::npos) return {};
                const auto start = at + name.size() + 3;
                return line.substr(start, line.find('"', start) - start);
            };
            if (line.rfind("node:", 0) == 0) {
                const std::string title = field("title"), label = field("label");
                const auto bytes = label.rfind("\\n");
                long size = -1;
                if (bytes != std::string::npos && label.find(" bytes (", bytes) != std::string::npos)
                    size = std::strtol(label.c_str() + bytes + 2, nullptr, 10);
                auto [it, added] = frame.emplace(title, size);
                if (!added && size >= 0) it->second = size;
            } else if (line.rfind("edge:", 0) == 0) {
                calls.emplace(field("sourcename"), field("targetname"));
            }
        }
    }
    // Bytes, and whether every function on the way had a figure.
    std::pair<long, bool> deepest(const std::string& title, int depth = 0) const {
        const auto f = frame.find(title);
        if (f == frame.end() || f->second < 0 || depth > 64) return {0, false};
        long below = 0;
        bool known = true;
        const auto [first, last] = calls.equal_range(title);
        for (auto c = first; c != last; ++c) {
            const auto [bytes, all] = deepest(c->second, depth + 1);
            below = std::max(below, bytes);
            known = known && all;
        }
        return {f->second + below, known};
    }
};

struct Size {
    unsigned long code = 0, tables = 0;
    bool found = false;
};

// Lines "<symbol> <code bytes> <table bytes>" (bench/qemu_costs.cmake: the
// entry linked alone with --gc-sections, arm-none-eabi-size -A).
std::map<std::string, Size> read_sizes(const std::string& path) {
    std::map<std::string, Size> sizes;
    std::ifstream in(path);
    std::string symbol;
    Size s;
    while (in >> symbol >> s.code >> s.tables) sizes[symbol] = {s.code, s.tables, true};
    return sizes;
}

struct Column {
    std::string label, core;
    unsigned real_size = 0;
    Outputs outputs;
    std::map<std::string, Size> sizes;
    CallGraph graph;
};

// label|core|float or double|cost results, comma-separated|sizes|call-graph files, comma-separated
std::optional<Column> read_column(const std::string& line) {
    const auto fields = split(line, '|');
    if (fields.size() != 6) return std::nullopt;
    Column c;
    c.label = fields[0];
    c.core = fields[1];
    c.real_size = fields[2] == "float" ? sizeof(float) : sizeof(double);
    for (const auto& file : split(fields[3], ',')) {
        auto outputs = read_outputs(file);
        if (!outputs) return std::nullopt;
        if (c.outputs.calibration_ticks != 0 && (outputs->calibration_ticks != c.outputs.calibration_ticks ||
                                                 outputs->calibration_instructions != c.outputs.calibration_instructions)) {
            std::cerr << "error: " << file << " calibrates the counter differently from the column's other runs\n";
            return std::nullopt;
        }
        c.outputs.calibration_ticks = outputs->calibration_ticks;
        c.outputs.calibration_instructions = outputs->calibration_instructions;
        c.outputs.costs.insert(outputs->costs.begin(), outputs->costs.end());
    }
    c.sizes = read_sizes(fields[4]);
    for (const auto& file : split(fields[5], ',')) c.graph.read(file);
    return c;
}

struct Cost {
    std::uint64_t min = 0, max = 0;
    bool exact = true;
    std::uint32_t stack = 0;
    std::size_t samples = 0;
};

// Instructions per call, net of an empty call: ticks times instructions per
// tick over the repetitions, to the nearest integer (exact when the two
// readings' quantisation, 2 ticks, is under half an instruction per call).
std::optional<Cost> cost_of(const Column& c, const std::string& name) {
    const auto found = c.outputs.costs.find(name);
    if (found == c.outputs.costs.end() || found->second.empty()) return std::nullopt;
    const double per_tick = static_cast<double>(c.outputs.calibration_instructions) /
                            static_cast<double>(c.outputs.calibration_ticks);
    Cost cost;
    cost.min = ~std::uint64_t{0};
    for (const auto& s : found->second) {
        const double raw =
            (static_cast<double>(s.ticks) - static_cast<double>(s.empty_ticks)) * per_tick / s.repetitions;
        const auto n = static_cast<std::uint64_t>(std::llround(raw));
        cost.exact = cost.exact && 2.0 * per_tick / s.repetitions < 0.5;
        cost.min = std::min(cost.min, n);
        cost.max = std::max(cost.max, n);
        cost.stack = std::max(cost.stack, s.stack);
        ++cost.samples;
    }
    return cost;
}

std::string json_string(const std::string& s) {
    std::string out = "\"";
    for (char ch : s) {
        if (ch == '"' || ch == '\\') out += '\\';
        out += ch;
    }
    return out + "\"";
}

std::string with_commas(std::uint64_t n) {
    std::string digits = std::to_string(n), out;
    for (std::size_t i = 0; i < digits.size(); ++i) {
        if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
        out += digits[i];
    }
    return out;
}

std::string range(const Cost& c) {
    return c.min == c.max ? with_commas(c.min) : with_commas(c.min) + "-" + with_commas(c.max);
}

int costs(const std::string& markdown_path, const std::string& json_path, const std::string& inputs_path,
          const std::string& compiler, const std::vector<std::string>& column_lines) {
    const auto inputs = read_inputs(inputs_path);
    std::vector<Column> columns;
    for (const auto& line : column_lines) {
        auto c = read_column(line);
        if (!c) usage_error("bad column: " + line);
        const double per_tick = static_cast<double>(c->outputs.calibration_instructions) /
                                static_cast<double>(std::max<std::uint64_t>(c->outputs.calibration_ticks, 1));
        if (c->outputs.calibration_ticks == 0 || per_tick != std::floor(per_tick)) {
            std::cerr << "error: " << c->label << ": the counter's calibration is not a whole number of instructions"
                      << " per tick (" << per_tick << "): was QEMU run with -icount shift=0?\n";
            return 1;
        }
        columns.push_back(std::move(*c));
    }
    // Rows: every (spec, entry, variant), in registry order.
    std::vector<const ambc_qemu_entry*> rows;
    std::set<std::string> seen;
    for (const auto& r : registry())
        if (seen.insert(full_name(*r.entry)).second) rows.push_back(r.entry);

    std::ostringstream md, json;
    md << "# Firmware cost of the generated code under QEMU\n\n"
          "Written by `cmake --build build --target bench-qemu-costs` (bench/qemu_costs.cmake); do not edit.\n"
          "Instructions per call under `qemu-system-arm -icount shift=0` (SysTick, calibrated: "
       << (columns.empty() ? 0 : columns[0].outputs.calibration_instructions / columns[0].outputs.calibration_ticks)
       << " instructions a tick),\n"
          "net of an empty call through the same pointer, min-max over the first inputs the firmware test draws;\n"
          "they include reading the arguments in place and copying the result out (a few instructions; see\n"
          "docs/firmware.md). Instruction counts, not cycles: QEMU models no pipeline, FPU latency or wait state.\n"
          "Flash: the entry point linked alone (`--gc-sections`, `-e` its symbol), code + tables and constants.\n"
          "Stack: bytes one call dirtied (painted), and in parentheses GCC's static figure along the deepest\n"
          "call path (`-fstack-usage`, `-fcallgraph-info=su`; `>=` where a library callee has none).\n"
          "`+ - * /`: one call's operations counted with bench/flop_count.hpp (a multiply-add is two),\n"
          "where its scalar can stand in for T. Built by "
       << compiler << " with the flags of tests/qemu/firmware:\n"
          "-std=c++17 -O2 -fno-exceptions -fno-rtti -fno-math-errno, GCC's default contraction (fused multiply-adds).\n\n";
    md << "| spec | entry point | variant |";
    for (const auto& c : columns) md << " " << c.label << " instructions | flash code + tables [B] | stack [B] |";
    md << " + - * / |\n|---|---|---|";
    for (std::size_t i = 0; i < columns.size(); ++i) md << "--:|--:|--:|";
    md << "--:|\n";
    json << "{\n  \"compiler\": " << json_string(compiler) << ",\n  \"columns\": [";
    for (std::size_t i = 0; i < columns.size(); ++i)
        json << (i ? ", " : "") << "{\"label\": " << json_string(columns[i].label) << ", \"core\": "
             << json_string(columns[i].core) << ", \"real\": \""
             << (columns[i].real_size == sizeof(float) ? "float" : "double") << "\", \"instructions_per_tick\": "
             << columns[i].outputs.calibration_instructions / columns[i].outputs.calibration_ticks << "}";
    json << "],\n  \"entries\": [\n";
    int missing = 0;
    for (std::size_t row = 0; row < rows.size(); ++row) {
        const auto& e = *rows[row];
        md << "| " << e.spec << " | `" << e.entry << "` | " << e.variant << " |";
        json << "    {\"spec\": " << json_string(e.spec) << ", \"entry\": " << json_string(e.entry)
             << ", \"variant\": " << json_string(e.variant);
        // The operation count, from the double entry's first input (the counted entries have no branch on it).
        std::optional<unsigned long> operations;
        for (const auto& r : registry())
            if (full_name(*r.entry) == full_name(e) && r.entry->real_size == sizeof(double) && r.entry->operations) {
                const auto in = inputs.find(with_real(key(e), sizeof(double)));
                if (in != inputs.end())
                    operations = r.entry->operations(reinterpret_cast<const double*>(in->second.values.data()));
            }
        json << ", \"costs\": [";
        for (std::size_t i = 0; i < columns.size(); ++i) {
            const auto& c = columns[i];
            const std::string name = with_real(full_name(e), c.real_size);
            const auto cost = cost_of(c, name);
            std::string symbol;
            for (const auto& r : registry())
                if (full_name(*r.entry) == full_name(e) && r.entry->real_size == c.real_size) symbol = r.entry->symbol;
            const auto size = c.sizes.find(symbol);
            const auto [static_stack, stack_known] = c.graph.deepest(symbol);
            if (!cost) {
                ++missing;
                md << " - | - | - |";
                json << (i ? ", " : "") << "null";
                continue;
            }
            md << " " << range(*cost) << (cost->exact ? "" : " (approx.)") << " |";
            if (size != c.sizes.end())
                md << " " << with_commas(size->second.code) << " + " << with_commas(size->second.tables) << " |";
            else
                md << " ? |";
            if (c.graph.frame.count(symbol))
                md << " " << cost->stack << " (" << (stack_known ? "" : ">= ") << static_stack << ") |";
            else
                md << " " << cost->stack << " |";
            json << (i ? ", " : "") << "{\"instructions_min\": " << cost->min << ", \"instructions_max\": " << cost->max
                 << ", \"exact\": " << (cost->exact ? "true" : "false") << ", \"samples\": " << cost->samples
                 << ", \"stack_measured\": " << cost->stack << ", \"stack_static\": " << static_stack
                 << ", \"stack_static_complete\": " << (stack_known ? "true" : "false");
            if (size != c.sizes.end())
                json << ", \"flash_code\": " << size->second.code << ", \"flash_tables\": " << size->second.tables;
            json << "}";
        }
        json << "]";
        if (operations) {
            md << " " << *operations << " |\n";
            json << ", \"operations\": " << *operations;
        } else {
            md << " - |\n";
        }
        json << "}" << (row + 1 < rows.size() ? "," : "") << "\n";
    }
    json << "  ]\n}\n";
    std::ofstream(markdown_path) << md.str();
    std::ofstream(json_path) << json.str();
    if (missing > 0) std::cerr << "warning: " << missing << " figures missing (an entry not run on a column)\n";
    return 0;
}

// ---- selftest --------------------------------------------------------------

// The comparison must be able to fail: the host plays the firmware (its own
// results written as the firmware writes them), then spoils them one way at
// a time, and compare must accept the true results and refuse each spoilt
// set (a differing bit, an error past the bound, a missing entry).
int selftest(const std::string& directory) {
    const std::string inputs_path = directory + "/selftest-inputs.bin";
    const std::string results_path = directory + "/selftest-results.bin";
    if (write_inputs({sizeof(float), sizeof(double)}, 5, inputs_path) != 0) return 1;
    const auto inputs = read_inputs(inputs_path);
    const auto all = registry();
    const std::string file = all.front().file;
    enum class Spoil { none, last_bit, far, missing };
    const auto write_results = [&](Spoil spoil) {
        std::string out = AMBC_QEMU_OUTPUT_MAGIC;
        bool spoilt = false;
        for (const auto& r : all) {
            const auto& e = *r.entry;
            const auto in = inputs.find(with_real(key(e), e.real_size));
            if (r.file != file || in == inputs.end()) continue;
            std::string values = host_results(e, in->second);
            if (!spoilt && spoil == Spoil::missing && e.real_size == sizeof(double)) {
                spoilt = true;
                continue;
            }
            if (!spoilt && e.real_size == sizeof(double) && (spoil == Spoil::last_bit || spoil == Spoil::far)) {
                // The largest output of the first sample, so that "far" is far in units of it.
                auto* v = reinterpret_cast<double*>(values.data());
                std::size_t at = 0;
                for (std::size_t o = 0; o < e.output_count; ++o)
                    if (std::abs(v[o]) > std::abs(v[at])) at = o;
                if (v[at] != 0.0) {
                    spoilt = true;
                    v[at] = spoil == Spoil::last_bit ? std::nextafter(v[at], 2 * v[at]) : v[at] * (1 + 1e-12);
                }
            }
            put_u32(out, AMBC_QEMU_RECORD_RESULTS);
            const std::string name = full_name(e);
            put_u32(out, static_cast<std::uint32_t>(name.size()));
            out += name;
            put_u32(out, e.real_size);
            put_u32(out, e.output_count);
            put_u32(out, in->second.samples);
            out += values;
        }
        std::ofstream(results_path, std::ios::binary) << out;
        return spoil == Spoil::none || spoilt;
    };
    struct Case {
        Spoil spoil;
        bool exact;
        int expected;
        const char* what;
    };
    const Case cases[] = {
        {Spoil::none, true, 0, "the host's own results, bit for bit"},
        {Spoil::none, false, 0, "the host's own results, within the bounds"},
        {Spoil::last_bit, true, 1, "one value 1 ulp off, bit for bit"},
        {Spoil::last_bit, false, 0, "one value 1 ulp off, within the bounds"},
        {Spoil::far, false, 1, "one value thousands of ulp off (1e-12 relative), within the bounds"},
        {Spoil::missing, true, 1, "an entry point's results missing"},
    };
    int wrong = 0;
    for (const auto& c : cases) {
        if (!write_results(c.spoil)) {
            std::cerr << "selftest: could not spoil the results for: " << c.what << "\n";
            ++wrong;
            continue;
        }
        const int status = compare(inputs_path, results_path, file, c.exact);
        std::printf("selftest: %s: compare %s\n", c.what, status == 0 ? "accepts" : "refuses");
        if (status != c.expected) {
            std::printf("selftest: WRONG, expected compare to %s\n", c.expected == 0 ? "accept" : "refuse");
            ++wrong;
        }
    }
    return wrong == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
    const std::vector<std::string> args(argv + 1, argv + argc);
    if (args.empty()) usage_error("no command");
    if (args[0] == "inputs" && args.size() == 4) {
        std::vector<unsigned> real_sizes;
        for (const auto& real : split(args[1], ','))
            real_sizes.push_back(real == "float" ? sizeof(float) : real == "double" ? sizeof(double) : 0);
        const unsigned long samples = std::strtoul(args[2].c_str(), nullptr, 10);
        if (real_sizes.empty() || std::count(real_sizes.begin(), real_sizes.end(), 0u) || samples == 0 || samples > 100000)
            usage_error("inputs <float|double|float,double> <samples, 1 or more> <out>");
        return write_inputs(real_sizes, static_cast<unsigned>(samples), args[3]);
    }
    if (args[0] == "compare" && args.size() == 5 && (args[4] == "exact" || args[4] == "fma"))
        return compare(args[1], args[2], args[3], args[4] == "exact");
    if (args[0] == "selftest" && args.size() == 2) return selftest(args[1]);
    if (args[0] == "symbols" && args.size() == 1) {
        for (const auto& r : registry())
            std::printf("%s %s %s\n", r.file.c_str(), r.entry->real_size == sizeof(float) ? "float" : "double",
                        r.entry->symbol);
        return 0;
    }
    if (args[0] == "costs" && args.size() >= 6)
        return costs(args[1], args[2], args[3], args[4], std::vector<std::string>(args.begin() + 5, args.end()));
    usage_error("bad arguments");
}

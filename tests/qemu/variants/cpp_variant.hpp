// What the C++ variants share: an entry point written once as a template on
// the real type, struct Name { template <typename T> static auto run(args); },
// becomes one ambc_qemu_entry per real type (float, double) by
// AMBC_QEMU_CPP_ENTRY below. Its arguments (T or std::arrays of T) are the
// flat input array in order, and its result (T, std::arrays of T, or a
// std::tuple of such and of bool and int) is the flat output array in order;
// the counts come from the types.
#pragma once

#include <array>
#include <cstddef>
#include <tuple>
#include <type_traits>
#include <utility>

#include "ambc_qemu.h"

#ifdef AMBC_QEMU_HOST
#include "flop_count.hpp"
#endif

namespace ambc_qemu {

template <typename V>
struct Flat {
    static constexpr std::size_t count = 1;
    template <typename Sink>
    static void write(Sink*& out, const V& v) {
        *out++ = static_cast<Sink>(v);
    }
};

template <typename V, std::size_t N>
struct Flat<std::array<V, N>> {
    static constexpr std::size_t count = N * Flat<V>::count;
    template <typename Sink>
    static void write(Sink*& out, const std::array<V, N>& a) {
        for (const auto& v : a) Flat<V>::write(out, v);
    }
};

template <typename... V>
struct Flat<std::tuple<V...>> {
    static constexpr std::size_t count = (Flat<V>::count + ... + 0);
    template <typename Sink>
    static void write(Sink*& out, const std::tuple<V...>& t) {
        std::apply([&out](const auto&... v) { (Flat<std::decay_t<decltype(v)>>::write(out, v), ...); }, t);
    }
};

// bool and int results (a fault mask refused, Newton's iterations) travel as reals.
template <>
struct Flat<bool> {
    static constexpr std::size_t count = 1;
    template <typename Sink>
    static void write(Sink*& out, bool v) {
        *out++ = v ? Sink(1) : Sink(0);
    }
};
template <>
struct Flat<int> {
    static constexpr std::size_t count = 1;
    template <typename Sink>
    static void write(Sink*& out, int v) {
        *out++ = static_cast<Sink>(v);
    }
};

template <typename F>
struct Signature;
template <typename R, typename... A>
struct Signature<R (*)(A...)> {
    using Result = std::decay_t<R>;
    using Arguments = std::tuple<std::decay_t<A>...>;
};

template <typename Entry, typename T>
using EntrySignature = Signature<decltype(&Entry::template run<T>)>;

template <typename Entry, typename T>
inline constexpr std::size_t input_count = Flat<typename EntrySignature<Entry, T>::Arguments>::count;
template <typename Entry, typename T>
inline constexpr std::size_t output_count = Flat<typename EntrySignature<Entry, T>::Result>::count;

// Whether V is T or std::arrays of T, laid out as that many T in a row.
template <typename V, typename T>
struct PlainOf : std::is_same<V, T> {};
template <typename V, std::size_t N, typename T>
struct PlainOf<std::array<V, N>, T> : PlainOf<V, T> {};
template <typename V, typename T>
inline constexpr bool plain = PlainOf<V, T>::value && sizeof(V) == Flat<V>::count * sizeof(T);

template <typename... A>
constexpr std::array<std::size_t, sizeof...(A) + 1> offsets(std::tuple<A...>*) {
    std::array<std::size_t, sizeof...(A) + 1> at{};
    const std::size_t counts[] = {Flat<A>::count..., 0};
    for (std::size_t i = 0; i < sizeof...(A); ++i) at[i + 1] = at[i] + counts[i];
    return at;
}

// The body of every wrapper: the arguments are the input array itself (an
// std::array<T, N> is N T in a row), and the result is copied to the output
// array, so that a cost figure is the call as firmware makes it on data in
// place, plus the copy of its result. (Built in the output array instead,
// the result may alias the inputs for all the compiler knows, and
// bias::currents reloads its force for every coil: 107 instructions on M4F
// instead of 98.)
template <typename Entry, typename T, typename... A, std::size_t... I>
inline void call_in_place(const T* in, void* out, std::tuple<A...>*, std::index_sequence<I...>) {
    using Result = typename EntrySignature<Entry, T>::Result;
    static_assert((plain<A, T> && ...), "an argument that is not T or arrays of T");
    constexpr auto at = offsets(static_cast<std::tuple<A...>*>(nullptr));
    const Result result = Entry::template run<T>(*reinterpret_cast<const A*>(in + at[I])...);
    T* sink = static_cast<T*>(out);
    Flat<Result>::write(sink, result);
}

template <typename Entry, typename T>
inline void call(const T* in, void* out) {
    using Arguments = typename EntrySignature<Entry, T>::Arguments;
    call_in_place<Entry, T>(in, out, static_cast<Arguments*>(nullptr),
                            std::make_index_sequence<std::tuple_size_v<Arguments>>{});
}

template <std::size_t N>
constexpr unsigned total(const ambc_qemu_range (&ranges)[N]) {
    unsigned sum = 0;
    for (const auto& r : ranges) sum += r.count;
    return sum;
}

#ifdef AMBC_QEMU_HOST
// + - * / of one call in double on these inputs (bench/flop_count.hpp).
template <typename Entry>
unsigned long operations(const double* in) {
    using flop_count::Counted;
    static_assert(sizeof(Counted) == sizeof(double), "Counted must be laid out as the double it holds");
    std::array<Counted, output_count<Entry, Counted>> out{};
    const auto counted = flop_count::count([&] { call<Entry, Counted>(reinterpret_cast<const Counted*>(in), out.data()); });
    return static_cast<unsigned long>(counted.operations);
}
#define AMBC_QEMU_OPERATIONS_COUNTED(Entry) &::ambc_qemu::operations<Entry>
#else
#define AMBC_QEMU_OPERATIONS_COUNTED(Entry) nullptr
#endif
// No count: the entry's code needs more of a scalar than flop_count::Counted
// offers (std::sqrt, std::trunc, std::numeric_limits, conversion to int).
#define AMBC_QEMU_OPERATIONS_UNCOUNTED(Entry) nullptr

}  // namespace ambc_qemu

// One entry point in float and in double. Spec: the spec's name (an
// identifier); Entry: the struct with run<T>(); name: the entry's string for
// every variant; ranges: a `constexpr ambc_qemu_range[]` of its inputs;
// counting: COUNTED or UNCOUNTED.
#define AMBC_QEMU_CPP_ENTRY_TYPE(Spec, Entry, name, ranges, counting, T)                                     \
    extern "C" void ambc_qemu_cpp_##Spec##_##Entry##_##T(const void* in, void* out) {                         \
        ::ambc_qemu::call<Entry, T>(static_cast<const T*>(in), out);                                          \
    }                                                                                                         \
    static_assert(::ambc_qemu::total(ranges) == ::ambc_qemu::input_count<Entry, T>,                           \
                  #ranges " does not cover the inputs of " name);                                            \
    const ambc_qemu_entry Spec##_##Entry##_##T = {                                                            \
        #Spec, name, "c++", sizeof(T), ::ambc_qemu::input_count<Entry, T>, ::ambc_qemu::output_count<Entry, T>, \
        ranges, sizeof(ranges) / sizeof(ranges[0]), &ambc_qemu_cpp_##Spec##_##Entry##_##T,                    \
        "ambc_qemu_cpp_" #Spec "_" #Entry "_" #T, AMBC_QEMU_OPERATIONS_##counting(Entry)};

#define AMBC_QEMU_CPP_ENTRY(Spec, Entry, name, ranges, counting)            \
    AMBC_QEMU_CPP_ENTRY_TYPE(Spec, Entry, name, ranges, counting, float) \
    AMBC_QEMU_CPP_ENTRY_TYPE(Spec, Entry, name, ranges, counting, double)

// An entry's two descriptors, for the variant's table (ambc_qemu_entries_<file>()).
#define AMBC_QEMU_CPP_LIST_ENTRY(Spec, Entry) &Spec##_##Entry##_float, &Spec##_##Entry##_double,

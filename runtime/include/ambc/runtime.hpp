// ambc runtime: the few fixed-size types and helpers that generated actuator
// headers build on. Header-only, C++17, standard library only: no heap, no
// exceptions, nothing that depends on the spec. A name added to namespace
// ambc in any runtime header is refused as a spec's name without more ado:
// the build finds them all (cmake/runtime_names.cmake).
#pragma once

#if (defined(_MSVC_LANG) ? _MSVC_LANG : __cplusplus) < 201703L
#error "ambc/runtime.hpp needs C++17 or later: compile with -std=c++17 (or a later standard)"
#endif

#include <array>
#include <cstddef>

namespace ambc {

inline constexpr const char* runtime_version = "0.1.0";

template <typename T, std::size_t N>
using Vector = std::array<T, N>;

// Row-major: m[row][column].
template <typename T, std::size_t Rows, std::size_t Cols>
using Matrix = std::array<std::array<T, Cols>, Rows>;

template <typename T, std::size_t Rows, std::size_t Cols>
constexpr Vector<T, Rows> multiply(const Matrix<T, Rows, Cols>& a, const Vector<T, Cols>& x) noexcept {
    Vector<T, Rows> y{};
    for (std::size_t r = 0; r < Rows; ++r) {
        T sum = T(0);
        for (std::size_t c = 0; c < Cols; ++c) sum += a[r][c] * x[c];
        y[r] = sum;
    }
    return y;
}

// x' A y: a force component from a force matrix, F_j = î' X_j î.
template <typename T, std::size_t N>
constexpr T quadratic_form(const Matrix<T, N, N>& a, const Vector<T, N>& x, const Vector<T, N>& y) noexcept {
    T sum = T(0);
    for (std::size_t r = 0; r < N; ++r) {
        T row = T(0);
        for (std::size_t c = 0; c < N; ++c) row += a[r][c] * y[c];
        sum += x[r] * row;
    }
    return sum;
}

template <typename T, std::size_t N>
constexpr T quadratic_form(const Matrix<T, N, N>& a, const Vector<T, N>& x) noexcept {
    return quadratic_form(a, x, x);
}

// The outputs y = C x + D u of a state space at one state and input.
template <typename T, std::size_t States, std::size_t Inputs, std::size_t Outputs>
constexpr Vector<T, Outputs> state_space_output(const Matrix<T, Outputs, States>& c, const Matrix<T, Outputs, Inputs>& d,
                                                const Vector<T, States>& x, const Vector<T, Inputs>& u) noexcept {
    Vector<T, Outputs> y{};
    for (std::size_t r = 0; r < Outputs; ++r) {
        T sum = T(0);
        for (std::size_t k = 0; k < States; ++k) sum += c[r][k] * x[k];
        for (std::size_t k = 0; k < Inputs; ++k) sum += d[r][k] * u[k];
        y[r] = sum;
    }
    return y;
}

// One sample of a discrete state space: returns y[k] = C x[k] + D u[k] and
// advances x to x[k+1] = A x[k] + B u[k]. What every generated `step()` calls.
template <typename T, std::size_t States, std::size_t Inputs, std::size_t Outputs>
constexpr Vector<T, Outputs> state_space_step(const Matrix<T, States, States>& a, const Matrix<T, States, Inputs>& b,
                                              const Matrix<T, Outputs, States>& c, const Matrix<T, Outputs, Inputs>& d,
                                              Vector<T, States>& x, const Vector<T, Inputs>& u) noexcept {
    const Vector<T, Outputs> y = state_space_output(c, d, x, u);
    Vector<T, States> next{};
    for (std::size_t r = 0; r < States; ++r) {
        T sum = T(0);
        for (std::size_t k = 0; k < States; ++k) sum += a[r][k] * x[k];
        for (std::size_t k = 0; k < Inputs; ++k) sum += b[r][k] * u[k];
        next[r] = sum;
    }
    x = next;
    return y;
}

}  // namespace ambc

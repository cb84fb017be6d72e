// Saturating force requests: what an emitted bias bank (<name>_bias.hpp)
// clamps a request with, and how every emitted inverse reads NaN and
// infinite requests. Header-only, C++17, no heap, no exceptions; T is the
// scalar (float or double).
//
// Under a bias linearization (bias paper eq 28) the flux density of every
// iron element is affine in the force: B_i(F) = bias_i + gain_i . F, with
// |bias_i| < B_sat. Along a direction u the force t*u first saturates an
// element at t = (B_sat - sign(g_i) bias_i) / |g_i|, g_i = gain_i . u: the
// load capacity in that direction (eq 44 for one direction; the compiler's
// solve::capacity_along computes the same from V_s and W).
#pragma once

#if (defined(_MSVC_LANG) ? _MSVC_LANG : __cplusplus) < 201703L
#error "ambc/saturation.hpp needs C++17 or later: compile with -std=c++17 (or a later standard)"
#endif

#include <array>
#include <cstddef>
#include <limits>

namespace ambc {

// The largest t >= 0 with |bias_i + t gain_i . u| <= saturation for every
// element; infinite when no element's flux changes along u.
template <typename T, std::size_t Elements, std::size_t Dofs>
constexpr T capacity_along(const std::array<T, Elements>& bias, const std::array<std::array<T, Dofs>, Elements>& gain,
                           T saturation, const std::array<T, Dofs>& u) noexcept {
    T t = std::numeric_limits<T>::infinity();
    for (std::size_t i = 0; i < Elements; ++i) {
        T g = T(0);
        for (std::size_t k = 0; k < Dofs; ++k) g += gain[i][k] * u[k];
        const T size = g < T(0) ? -g : g;
        if (!(size > T(0))) continue;
        const T limit = (saturation - (g > T(0) ? bias[i] : -bias[i])) / size;
        if (limit < t) t = limit;
    }
    return t > T(0) ? t : T(0);  // also a NaN bound
}

template <typename T, std::size_t N>
constexpr bool any_infinite(const std::array<T, N>& force) noexcept {
    constexpr T largest = std::numeric_limits<T>::max();
    for (T f : force)
        if (f > largest || f < -largest) return true;
    return false;
}

// A request as the inverses read it: NaN components count as 0 (no request
// along them); if a component is infinite, the request points along the
// infinite ones (each +-big, the rest 0), so that its direction survives and
// its size is beyond what any table or capacity holds. Finite requests pass
// unchanged.
// A finite request is the common case and returns after one comparison per
// component (|f| <= largest fails for NaN and for infinities alike): a
// look-up's budget is some twenty nanoseconds, and the general case below
// costs a few of them in compares and branches.
template <typename T, std::size_t N>
constexpr std::array<T, N> sanitized_request(const std::array<T, N>& force, T big) noexcept {
    constexpr T largest = std::numeric_limits<T>::max();
    bool finite = true;
    for (T f : force) finite &= (f < T(0) ? -f : f) <= largest;
    if (finite) return force;
    const bool infinite = any_infinite(force);
    std::array<T, N> request{};
    for (std::size_t k = 0; k < N; ++k) {
        const T f = force[k];
        if (infinite)
            request[k] = f > largest ? big : f < -largest ? -big : T(0);
        else
            request[k] = f <= largest && f >= -largest ? f : T(0);  // NaN fails both
    }
    return request;
}

// `force` scaled back along its own direction to the capacity in that
// direction, unchanged within it (sanitized_request's reading of NaN and
// infinite components; an infinite request is always clamped). The result is
// always finite.
template <typename T, std::size_t Elements, std::size_t Dofs>
constexpr std::array<T, Dofs> scale_to_capacity(const std::array<T, Elements>& bias,
                                                const std::array<std::array<T, Dofs>, Elements>& gain, T saturation,
                                                const std::array<T, Dofs>& force) noexcept {
    constexpr T largest = std::numeric_limits<T>::max();
    const bool infinite = any_infinite(force);
    const std::array<T, Dofs> request = sanitized_request(force, T(1));
    T size = T(0);  // max |request_k|
    for (T f : request) size = (f < T(0) ? -f : f) > size ? (f < T(0) ? -f : f) : size;
    if (!(size > T(0))) return request;  // nothing asked
    std::array<T, Dofs> u{};
    for (std::size_t k = 0; k < Dofs; ++k) u[k] = request[k] / size;
    const T limit = capacity_along<T, Elements, Dofs>(bias, gain, saturation, u);
    if (!infinite && size <= limit) return request;
    if (!(limit <= largest)) return u;  // no element saturates this way (not a solved linearization)
    for (std::size_t k = 0; k < Dofs; ++k) u[k] *= limit;
    return u;
}

}  // namespace ambc

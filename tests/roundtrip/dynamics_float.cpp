// The emitted dynamics headers under the controller-build flags (see
// tests/CMakeLists.txt), in T = float and T = double: one sampled step of
// each discrete plant from the same state and input. Any double arithmetic in
// the float instantiation fails the build (-Wdouble-promotion).
#include "dynamics_float.hpp"

#include "quad4_amplifier/quad4_amplifier_dynamics.hpp"
#include "thrust/thrust_dynamics.hpp"

namespace {

template <typename T, std::size_t N, std::size_t M>
std::array<T, N> step(const ambc::Matrix<T, N, N>& A, const ambc::Matrix<T, N, M>& B) {
    std::array<T, N> x{};
    std::array<T, M> u{};
    for (std::size_t i = 0; i < N; ++i) x[i] = T(1) / T(i + 1);
    for (std::size_t j = 0; j < M; ++j) u[j] = T(0.5);
    std::array<T, N> next{};
    for (std::size_t i = 0; i < N; ++i) {
        T sum = T(0);
        for (std::size_t k = 0; k < N; ++k) sum += A[i][k] * x[k];
        for (std::size_t j = 0; j < M; ++j) sum += B[i][j] * u[j];
        next[i] = sum;
    }
    return next;
}

template <typename T, std::size_t N>
std::vector<double> widen(const std::array<T, N>& a) {
    return std::vector<double>(a.begin(), a.end());
}

}  // namespace

namespace dynamics_float {

std::vector<double> thrust_step_float() {
    namespace d = ambc::thrust::dynamics::plant::discrete;
    return widen(step(d::A<float>, d::B<float>));
}
std::vector<double> thrust_step_double() {
    namespace d = ambc::thrust::dynamics::plant::discrete;
    return widen(step(d::A<double>, d::B<double>));
}
std::vector<double> quad4_step_float() {
    namespace d = ambc::quad4_amplifier::dynamics::plant::discrete;
    return widen(step(d::A<float>, d::B<float>));
}
std::vector<double> quad4_step_double() {
    namespace d = ambc::quad4_amplifier::dynamics::plant::discrete;
    return widen(step(d::A<double>, d::B<double>));
}
std::size_t quad4_algebraic_states_removed() {
    // 4 amplifier states, 3 current modes (one zero-inductance mode is no state), 4 rotor states.
    return 4 + 4 + 4 - ambc::quad4_amplifier::dynamics::plant::state_count;
}

}  // namespace dynamics_float

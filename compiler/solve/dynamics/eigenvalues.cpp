#include "solve/dynamics/eigenvalues.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

// LAPACK (Debian's liblapack, the reference implementation), Fortran calling
// convention: every argument by address, the lengths of character arguments
// appended (gfortran passes them as size_t).
extern "C" {
void dgeev_(const char* jobvl, const char* jobvr, const int* n, double* a, const int* lda, double* wr, double* wi, double* vl,
            const int* ldvl, double* vr, const int* ldvr, double* work, const int* lwork, int* info, std::size_t jobvl_length,
            std::size_t jobvr_length);
void dgebal_(const char* job, const int* n, double* a, const int* lda, int* ilo, int* ihi, double* scale, int* info,
             std::size_t job_length);
}

namespace ambc::solve {

namespace {

using cd = std::complex<double>;
using Eigen::Index;
using Eigen::MatrixXd;

static_assert(std::numeric_limits<long double>::digits > std::numeric_limits<double>::digits,
              "the second eigensolve needs a long double more precise than double");

void sort_values(std::vector<cd>& v) {
    std::sort(v.begin(), v.end(), [](cd a, cd b) {
        if (a.real() != b.real()) return a.real() < b.real();
        return a.imag() < b.imag();
    });
}

int lapack_size(Index n) {
    if (n > 100000) throw std::logic_error("eigenvalues: matrix too large for LAPACK's int sizes");
    return static_cast<int>(n);
}

// dgeev on a copy: it balances (dgebal 'B') before the Hessenberg QR.
std::vector<cd> lapack_eigenvalues(const MatrixXd& A) {
    const int n = lapack_size(A.rows());
    MatrixXd a = A;  // column-major, as LAPACK reads it
    std::vector<double> wr(static_cast<std::size_t>(n)), wi(static_cast<std::size_t>(n));
    double dummy = 0.0;
    const int one = 1;
    int info = 0, lwork = -1;
    double query = 0.0;
    dgeev_("N", "N", &n, a.data(), &n, wr.data(), wi.data(), &dummy, &one, &dummy, &one, &query, &lwork, &info, 1, 1);
    lwork = std::max(static_cast<int>(query), 4 * n);
    std::vector<double> work(static_cast<std::size_t>(lwork));
    dgeev_("N", "N", &n, a.data(), &n, wr.data(), wi.data(), &dummy, &one, &dummy, &one, work.data(), &lwork, &info, 1, 1);
    if (info != 0) return {};  // QR did not converge (or a bad argument): no values
    std::vector<cd> v;
    for (int i = 0; i < n; ++i) v.emplace_back(wr[static_cast<std::size_t>(i)], wi[static_cast<std::size_t>(i)]);
    return v;
}

// dgebal 'B': permutation and scaling by powers of two (exact).
MatrixXd balanced(const MatrixXd& A) {
    const int n = lapack_size(A.rows());
    MatrixXd a = A;
    int ilo = 0, ihi = 0, info = 0;
    std::vector<double> scale(static_cast<std::size_t>(n));
    dgebal_("B", &n, a.data(), &n, &ilo, &ihi, scale.data(), &info, 1);
    if (info != 0) throw std::logic_error("dgebal failed");
    return a;
}

}  // namespace

double VerifiedEigenvalues::allowance(std::size_t i) const {
    return relative_tolerance * std::abs(values[i]) + absolute_floor * balanced_norm;
}

std::vector<cd> VerifiedEigenvalues::values_zeroed() const {
    std::vector<cd> v = values;
    for (std::size_t i = 0; i < v.size(); ++i)
        if (std::abs(v[i]) <= error[i]) v[i] = 0.0;
    sort_values(v);
    return v;
}

bool VerifiedEigenvalues::accurate_or_zero() const {
    if (!finite) return false;
    for (std::size_t i = 0; i < values.size(); ++i)
        if (!(error[i] <= allowance(i)) && !(std::abs(values[i]) <= error[i])) return false;
    return true;
}

std::vector<cd> balanced_eigenvalues(const MatrixXd& A) {
    if (A.rows() == 0) return {};
    if (!A.allFinite()) return {};
    std::vector<cd> v = lapack_eigenvalues(A);
    sort_values(v);
    return v;
}

VerifiedEigenvalues verified_eigenvalues(const MatrixXd& A, double relative_tolerance, double absolute_floor) {
    VerifiedEigenvalues r;
    r.relative_tolerance = relative_tolerance;
    r.absolute_floor = absolute_floor;
    const Index n = A.rows();
    if (n == 0) return r;
    if (!A.allFinite()) {
        r.finite = false;
        r.accurate = false;
        return r;
    }
    const MatrixXd B = balanced(A);
    r.balanced_norm = B.cwiseAbs().colwise().sum().maxCoeff();
    std::vector<cd> first = lapack_eigenvalues(A);

    using LongMatrix = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
    Eigen::EigenSolver<LongMatrix> second(B.cast<long double>(), false);
    if (first.size() != static_cast<std::size_t>(n) || second.info() != Eigen::Success) {
        r.accurate = false;
        r.values = first;
        r.error.assign(first.size(), std::numeric_limits<double>::infinity());
        sort_values(r.values);
        return r;
    }
    std::vector<std::complex<long double>> other;
    for (Index i = 0; i < n; ++i) other.push_back(second.eigenvalues()(i));

    // Pair each double value with the nearest long double one not yet taken.
    std::vector<bool> taken(other.size(), false);
    std::vector<double> error(first.size());
    for (std::size_t i = 0; i < first.size(); ++i) {
        std::size_t best = other.size();
        long double distance = std::numeric_limits<long double>::infinity();
        for (std::size_t j = 0; j < other.size(); ++j) {
            if (taken[j]) continue;
            const long double d = std::abs(std::complex<long double>(first[i]) - other[j]);
            if (best == other.size() || d < distance) {
                best = j;
                distance = d;
            }
        }
        taken[best] = true;
        error[i] = static_cast<double>(distance);
    }
    // dgeev returns a complex pair as neighbours, the positive imaginary part first: one error for both.
    for (std::size_t i = 0; i + 1 < first.size(); ++i)
        if (first[i].imag() > 0.0 && first[i + 1] == std::conj(first[i])) error[i] = error[i + 1] = std::max(error[i], error[i + 1]);
    // A pair whose imaginary part is within its error is a real value (twice); then sort, errors alongside.
    std::vector<std::pair<cd, double>> both;
    for (std::size_t i = 0; i < first.size(); ++i) {
        const double im = std::abs(first[i].imag());
        if (im != 0.0 && im <= error[i])
            both.emplace_back(cd(first[i].real(), 0.0), error[i] + im);
        else
            both.emplace_back(first[i], error[i]);
    }
    std::sort(both.begin(), both.end(), [](const auto& a, const auto& b) {
        if (a.first.real() != b.first.real()) return a.first.real() < b.first.real();
        if (a.first.imag() != b.first.imag()) return a.first.imag() < b.first.imag();
        return a.second < b.second;
    });
    for (const auto& [value, e] : both) {
        r.values.push_back(value);
        r.error.push_back(e);
    }
    double worst_ratio = -1.0;
    for (std::size_t i = 0; i < r.values.size(); ++i) {
        const double ratio = r.error[i] / r.allowance(i);
        if (!(ratio <= 1.0)) r.accurate = false;
        if (!(ratio <= worst_ratio)) {
            worst_ratio = ratio;
            r.worst = i;
        }
    }
    return r;
}

std::string complex_text(cd v, int digits) {
    if (v.imag() == 0.0) return fmt::format("{:.{}g}", v.real(), digits);
    return fmt::format("{:.{}g}{}{:.{}g}j", v.real(), digits, v.imag() < 0 ? "-" : "+", std::abs(v.imag()), digits);
}

}  // namespace ambc::solve

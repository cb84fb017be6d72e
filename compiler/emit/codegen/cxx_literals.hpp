// Numbers as the generated headers write them, beside json_values.hpp (the
// same for the JSON report): a scalar as T(shortest round-trip literal), so
// that one header serves float and double, and vectors and matrices as the
// brace lists of std::array initialisers.
#pragma once

#include <Eigen/Dense>

#include <string>
#include <vector>

#include "emit/codegen/cxx_codegen.hpp"

namespace ambc::emit {

inline std::string scalar_literal(double value) { return "T(" + cxx_literal(value) + ")"; }

// {{a, b, c}}: one std::array<T, N> (std::vector<double> or an Eigen vector).
template <typename Values>
std::string braced_row(const Values& values) {
    std::string s = "{{";
    for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(values.size()); ++i)
        s += (i ? ", " : "") + scalar_literal(values[static_cast<std::size_t>(i)]);
    return s + "}}";
}

// A matrix row by row, one row a line, rows indented one step past `indent`.
inline std::string braced_matrix(const Eigen::MatrixXd& m, const std::string& indent) {
    std::string s = "{{\n";
    for (Eigen::Index r = 0; r < m.rows(); ++r)
        s += indent + "    " + braced_row(Eigen::VectorXd(m.row(r).transpose())) + (r + 1 < m.rows() ? ",\n" : "\n");
    return s + indent + "}}";
}

// Several matrices (one per dof, say) as an array of them.
inline std::string braced_matrices(const std::vector<Eigen::MatrixXd>& ms, const std::string& indent) {
    std::string s = "{{\n";
    for (std::size_t j = 0; j < ms.size(); ++j)
        s += indent + "    " + braced_matrix(ms[j], indent + "    ") + (j + 1 < ms.size() ? ",\n" : "\n");
    return s + indent + "}}";
}

}  // namespace ambc::emit

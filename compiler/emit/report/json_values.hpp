#pragma once
// Matrices and vectors as the JSON report writes them (docs/report.md): a
// matrix as an array of rows, a vector as a flat array.

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

namespace ambc::emit {

inline nlohmann::ordered_json matrix_rows(const Eigen::MatrixXd& m) {
    nlohmann::ordered_json out = nlohmann::ordered_json::array();
    for (Eigen::Index r = 0; r < m.rows(); ++r) {
        nlohmann::ordered_json row = nlohmann::ordered_json::array();
        for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
        out.push_back(row);
    }
    return out;
}

inline nlohmann::ordered_json vector_values(const Eigen::VectorXd& v) {
    nlohmann::ordered_json out = nlohmann::ordered_json::array();
    for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v(i));
    return out;
}

}  // namespace ambc::emit

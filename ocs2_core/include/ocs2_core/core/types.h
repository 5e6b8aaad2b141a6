#pragma once

#include <Eigen/Core>

namespace ocs2 {

/// Problem dimensions are run-time values (48/24 for the locomotion problem, 1..4 for textbook
/// problems), so everything uses dynamic-size Eigen objects, preallocated once per problem size.
using scalar_t = double;
using vector_t = Eigen::VectorXd;
using matrix_t = Eigen::MatrixXd;

}  // namespace ocs2

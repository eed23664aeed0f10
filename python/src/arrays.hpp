// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// NumPy <-> Eigen conversion for the Python module, with the checks every argument gets: a real
// dtype (float or int), the expected shape, finite entries. Errors are ValueError naming the
// argument, e.g. "Q: expected shape (3, 3), got (2, 3)".
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <string>

namespace tron::python {

namespace py = pybind11;

/// "Any size" for one dimension in the checks below.
inline constexpr Eigen::Index kAnySize = -1;

/// A matrix (rows x cols) from an array-like with ndim 2 (a scalar is accepted as 1 x 1 only
/// when rows == cols == 1). Throws py::value_error naming `name` on a wrong dtype, shape or a
/// non-finite entry.
/// With finite = false non-finite entries pass (values returned by user callbacks: the solver
/// treats them as numerical trouble).
Eigen::MatrixXd to_matrix(py::handle object, const std::string& name, Eigen::Index rows,
                          Eigen::Index cols, bool finite = true);

/// A vector of `size` entries from an array-like with ndim 1 (same checks as to_matrix).
Eigen::VectorXd to_vector(py::handle object, const std::string& name, Eigen::Index size,
                          bool finite = true);

/// A finite float from a Python number (ValueError naming `name` otherwise).
double to_double(py::handle object, const std::string& name);

/// Copies v into a new 1-d float64 array.
py::array_t<double> vector_to_numpy(const Eigen::Ref<const Eigen::VectorXd>& v);

/// Copies m (rows x cols) into a new C-ordered float64 array of shape (rows, cols).
py::array_t<double> matrix_to_numpy(const Eigen::Ref<const Eigen::MatrixXd>& m);

/// Copies the columns of a trajectory (dim x N, column k = point k) into a C-ordered array of
/// shape (N, dim): the Python convention of one row per time step.
py::array_t<double> trajectory_to_numpy(const Eigen::MatrixXd& trajectory);

/// The inverse of trajectory_to_numpy: an array of shape (N, dim) to a dim x N matrix, checked
/// like to_matrix.
Eigen::MatrixXd trajectory_from_numpy(py::handle object, const std::string& name, Eigen::Index n,
                                      Eigen::Index dim);

/// "(2, 3)" for an array's shape.
std::string shape_string(const py::array& array);

}  // namespace tron::python

// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// NumPy <-> Eigen conversion with dtype, shape and finiteness checks.
#include "arrays.hpp"

#include <cmath>
#include <cstring>

namespace tron::python {

namespace {

std::string expected_shape(Eigen::Index rows, Eigen::Index cols, int ndim) {
  auto dim = [](Eigen::Index d) { return d == kAnySize ? std::string("*") : std::to_string(d); };
  if (ndim == 1) return "(" + dim(rows) + ",)";
  return "(" + dim(rows) + ", " + dim(cols) + ")";
}

// The array behind `object` as float64, after checking that its dtype is a real number type
// (bool, complex, object and strings are refused rather than silently converted).
py::array_t<double, py::array::c_style> as_real_array(py::handle object, const std::string& name) {
  if (object.is_none()) throw py::value_error(name + ": expected an array, got None");
  py::array array;
  try {
    array = py::array::ensure(object);
  } catch (const py::error_already_set&) {
    array = py::array();
  }
  if (!array) {
    // np.asarray on ragged lists and the like: say what was wrong.
    try {
      array = py::module_::import("numpy").attr("asarray")(object);
    } catch (const py::error_already_set& e) {
      throw py::value_error(name + ": not convertible to a float array (" + e.what() + ")");
    }
  }
  const char kind = array.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u') {
    throw py::value_error(name + ": expected a real array (float or int dtype), got dtype " +
                          std::string(py::str(array.dtype())));
  }
  return py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(array);
}

void check_finite(const double* data, py::ssize_t count, const std::string& name) {
  for (py::ssize_t k = 0; k < count; ++k) {
    if (!std::isfinite(data[k])) {
      throw py::value_error(name + ": entries must be finite, got " + std::to_string(data[k]) +
                            " at flat index " + std::to_string(k));
    }
  }
}

}  // namespace

std::string shape_string(const py::array& array) {
  std::string s = "(";
  for (py::ssize_t d = 0; d < array.ndim(); ++d) {
    if (d > 0) s += ", ";
    s += std::to_string(array.shape(d));
  }
  if (array.ndim() == 1) s += ",";
  return s + ")";
}

Eigen::MatrixXd to_matrix(py::handle object, const std::string& name, Eigen::Index rows,
                          Eigen::Index cols, bool finite) {
  auto array = as_real_array(object, name);
  const bool scalar_ok = rows == 1 && cols == 1 && array.ndim() == 0;
  const bool shape_ok = array.ndim() == 2 && (rows == kAnySize || array.shape(0) == rows) &&
                        (cols == kAnySize || array.shape(1) == cols);
  if (!scalar_ok && !shape_ok) {
    throw py::value_error(name + ": expected shape " + expected_shape(rows, cols, 2) + ", got " +
                          shape_string(array));
  }
  const Eigen::Index r = scalar_ok ? 1 : array.shape(0);
  const Eigen::Index c = scalar_ok ? 1 : array.shape(1);
  if (finite) check_finite(array.data(), array.size(), name);
  Eigen::MatrixXd m(r, c);
  for (Eigen::Index i = 0; i < r; ++i) {
    for (Eigen::Index j = 0; j < c; ++j) m(i, j) = array.data()[i * c + j];
  }
  return m;
}

Eigen::VectorXd to_vector(py::handle object, const std::string& name, Eigen::Index size,
                          bool finite) {
  auto array = as_real_array(object, name);
  if (array.ndim() != 1 || (size != kAnySize && array.shape(0) != size)) {
    throw py::value_error(name + ": expected shape " + expected_shape(size, 0, 1) + ", got " +
                          shape_string(array));
  }
  if (finite) check_finite(array.data(), array.size(), name);
  Eigen::VectorXd v(array.shape(0));
  if (v.size() > 0) std::memcpy(v.data(), array.data(), sizeof(double) * v.size());
  return v;
}

double to_double(py::handle object, const std::string& name) {
  double value = 0.0;
  if (py::isinstance<py::bool_>(object)) {
    throw py::value_error(name + ": expected a number, got a bool");
  }
  try {
    value = py::float_(py::reinterpret_borrow<py::object>(object));
  } catch (const py::error_already_set&) {
    throw py::value_error(name + ": expected a number, got " +
                          std::string(py::str(py::type::of(object).attr("__name__"))));
  }
  if (!std::isfinite(value)) throw py::value_error(name + ": must be finite, got " + std::to_string(value));
  return value;
}

py::array_t<double> vector_to_numpy(const Eigen::Ref<const Eigen::VectorXd>& v) {
  py::array_t<double> out(v.size());
  if (v.size() > 0) std::memcpy(out.mutable_data(), v.data(), sizeof(double) * v.size());
  return out;
}

py::array_t<double> matrix_to_numpy(const Eigen::Ref<const Eigen::MatrixXd>& m) {
  py::array_t<double> out({m.rows(), m.cols()});
  double* data = out.mutable_data();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) data[i * m.cols() + j] = m(i, j);
  }
  return out;
}

py::array_t<double> trajectory_to_numpy(const Eigen::MatrixXd& trajectory) {
  // Column-major dim x N has the memory layout of a C-ordered (N, dim) array.
  py::array_t<double> out({trajectory.cols(), trajectory.rows()});
  if (trajectory.size() > 0) {
    std::memcpy(out.mutable_data(), trajectory.data(), sizeof(double) * trajectory.size());
  }
  return out;
}

Eigen::MatrixXd trajectory_from_numpy(py::handle object, const std::string& name, Eigen::Index n,
                                      Eigen::Index dim) {
  return to_matrix(object, name, n, dim).transpose();
}

}  // namespace tron::python

// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Pickle states (plain dicts of numbers, strings and arrays) of the module's value objects:
// solver results, TRON's dual weights and the linear side constraints, so that they can be
// sent to and from worker processes. A state records the format version it was written in.
#pragma once

#include <pybind11/pybind11.h>

#include "holders.hpp"
#include "tron/ocp/dual_weights.hpp"
#include "tron/solvers/trajectory_result.hpp"

namespace tron::python {

namespace py = pybind11;

/// Every field of a TrajectoryResult (the history as rows of numbers, x and u as arrays).
py::dict result_state(const solvers::TrajectoryResult& result);
/// The inverse of result_state; ValueError on a state of another version or missing fields.
solvers::TrajectoryResult result_from_state(const py::dict& state);

/// The weights' layout (horizon, pieces of each stage and terminal term) and log-weights.
py::dict dual_weights_state(const ocp::DualWeights& duals);
ocp::DualWeights dual_weights_from_state(const py::dict& state);

/// A LinearConstraint's cx, cu, d and kind; TypeError for other constraints (their functions
/// cannot be sent: rebuild them in the worker).
py::dict constraint_state(const ConstraintHolder& constraint);
std::shared_ptr<ConstraintHolder> constraint_from_state(const py::dict& state);

}  // namespace tron::python

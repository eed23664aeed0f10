// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// tron.LinearProblem: the linear problem format of DESIGN.md section 4 (waits for io).
#include "holders.hpp"

namespace tron::python {

void bind_linear(py::module_&) {}

}  // namespace tron::python

// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// tron.experiments: the paper's tasks as ready problems (waits for experiments/).
#include "holders.hpp"

namespace tron::python {

void bind_experiments(py::module_& m) { m.def_submodule("_experiments", "The paper's tasks."); }

}  // namespace tron::python

// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The extension module tron._tron; the package tron (python/tron/__init__.py) re-exports it.
#include "holders.hpp"

PYBIND11_MODULE(_tron, m) {
  m.doc() = "tron: trajectory optimisation with non-smooth costs (C++ core)";
  tron::python::bind_models(m);
  tron::python::bind_constraints(m);
  tron::python::bind_compiled(m);
  tron::python::bind_options(m);
  tron::python::bind_problem(m);
  tron::python::bind_solve(m);
  tron::python::bind_linear(m);
  tron::python::bind_experiments(m);
  tron::python::bind_testing(m);
  tron::python::bind_run(m);
}

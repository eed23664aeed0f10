// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The one list of the fields of every solver Options struct, in declaration order, with the
// kind of each: the Python option tables (options.cpp) are generated from it, a compile-time
// check below fails when a struct gains, loses or retypes a field the list does not follow,
// and tron._testing.option_lists() exposes it to the test that compares it with the headers.
//
// X(Kind, type, name), Kind one of:
//   Int, Double, Bool   a keyword of that type;
//   Vector              an Eigen::VectorXd keyword (None: empty);
//   Ilqr, Admm, Schedule  a nested IlqrOptions / AdmmOptions / core::ScheduleOptions, given as
//                       a dict of its fields;
//   Verbosity           the int verbosity (top level only: nested solvers do not log);
//   Log, Callback       the Python log sink and iteration callback (top level only);
//   Fixed               not a keyword: set from tron.solve's `solver` argument.
#pragma once

#include <Eigen/Core>
#include <iosfwd>
#include <type_traits>

#include "tron/core/iteration_record.hpp"
#include "tron/core/schedule.hpp"
#include "tron/solvers/admm.hpp"
#include "tron/solvers/augmented_lagrangian.hpp"
#include "tron/solvers/ilqr.hpp"
#include "tron/solvers/tron_ilqr.hpp"

// clang-format off
#define TRON_PYTHON_SCHEDULE_OPTIONS(X)                              \
  X(Double, double, eta_initial)                                     \
  X(Double, double, eta_decrease)                                    \
  X(Double, double, eta_min)                                         \
  X(Double, double, inner_tolerance_initial)                         \
  X(Double, double, inner_tolerance_decrease)                        \
  X(Double, double, inner_tolerance_min)                             \
  X(Double, double, inner_tolerance_eta_ratio)

#define TRON_PYTHON_ILQR_OPTIONS(X)                                  \
  X(Int, int, max_iterations)                                        \
  X(Double, double, gradient_tolerance)                              \
  X(Double, double, relative_decrease_tolerance)                     \
  X(Double, double, time_limit_s)                                    \
  X(Double, double, regularization_initial)                          \
  X(Double, double, regularization_min)                              \
  X(Double, double, regularization_max)                              \
  X(Double, double, regularization_increase)                         \
  X(Double, double, regularization_decrease)                         \
  X(Double, double, armijo)                                          \
  X(Double, double, backtrack)                                       \
  X(Bool, bool, interpolate_backtracking)                            \
  X(Int, int, max_line_search_steps)                                 \
  X(Bool, bool, second_order_dynamics)                               \
  X(Log, std::ostream*, log)                                         \
  X(Verbosity, int, verbosity)                                       \
  X(Callback, ::tron::core::IterationCallback, callback)

#define TRON_PYTHON_TRON_OPTIONS(X)                                  \
  X(Int, int, max_iterations)                                        \
  X(Schedule, ::tron::core::ScheduleOptions, schedule)               \
  X(Double, double, cost_scale)                                      \
  X(Vector, Eigen::VectorXd, initial_theta)                          \
  X(Int, int, max_inner_iterations)                                  \
  X(Double, double, stationarity_tolerance)                          \
  X(Double, double, gap_tolerance)                                   \
  X(Bool, bool, certify)                                             \
  X(Bool, bool, skip_certificates)                                   \
  X(Double, double, time_limit_s)                                    \
  X(Int, int, second_order_from_iteration)                           \
  X(Ilqr, ::tron::solvers::IlqrOptions, inner)                       \
  X(Log, std::ostream*, log)                                         \
  X(Verbosity, int, verbosity)                                       \
  X(Callback, ::tron::core::IterationCallback, callback)

#define TRON_PYTHON_ADMM_OPTIONS(X)                                  \
  X(Int, int, max_iterations)                                        \
  X(Double, double, rho)                                             \
  X(Int, int, max_inner_iterations)                                  \
  X(Double, double, inner_tolerance)                                 \
  X(Double, double, primal_tolerance)                                \
  X(Double, double, dual_tolerance)                                  \
  X(Bool, bool, adaptive_rho)                                        \
  X(Double, double, rho_balance)                                     \
  X(Double, double, rho_factor)                                      \
  X(Double, double, time_limit_s)                                    \
  X(Ilqr, ::tron::solvers::IlqrOptions, inner)                       \
  X(Log, std::ostream*, log)                                         \
  X(Verbosity, int, verbosity)                                       \
  X(Callback, ::tron::core::IterationCallback, callback)

#define TRON_PYTHON_AUGMENTED_LAGRANGIAN_OPTIONS(X)                  \
  X(Fixed, ::tron::solvers::AugmentedLagrangianInner, method)        \
  X(Int, int, max_iterations)                                        \
  X(Double, double, constraint_tolerance)                            \
  X(Double, double, stationarity_tolerance)                          \
  X(Double, double, penalty_initial)                                 \
  X(Double, double, penalty_increase)                                \
  X(Double, double, penalty_max)                                     \
  X(Double, double, violation_decrease)                              \
  X(Int, int, infeasible_patience)                                   \
  X(Bool, bool, constraint_hessians)                                 \
  X(Schedule, ::tron::core::ScheduleOptions, schedule)               \
  X(Vector, Eigen::VectorXd, initial_theta)                          \
  X(Int, int, max_inner_iterations)                                  \
  X(Ilqr, ::tron::solvers::IlqrOptions, inner)                       \
  X(Admm, ::tron::solvers::AdmmOptions, admm)                        \
  X(Double, double, time_limit_s)                                    \
  X(Log, std::ostream*, log)                                         \
  X(Verbosity, int, verbosity)                                       \
  X(Callback, ::tron::core::IterationCallback, callback)
// clang-format on

namespace tron::python::option_list_checks {

// The compile-time check: a struct with the listed members, in the listed order and types, has
// the layout of the Options struct only when the list names every member (a member missing
// from the list changes the size, except one hidden in padding, which the header-reading test
// catches), and each listed member must exist in the struct with exactly the listed type.
#define TRON_PYTHON_MIRROR_MEMBER(kind, type, name) type name;
#define TRON_PYTHON_CHECK_MEMBER(kind, type, name) \
  static_assert(std::is_same_v<decltype(Options::name), type>, "option list: type of " #name);

#define TRON_PYTHON_CHECK_OPTIONS(Layer, Struct, LIST)                                      \
  struct Struct##Mirror {                                                                   \
    LIST(TRON_PYTHON_MIRROR_MEMBER)                                                         \
  };                                                                                        \
  struct Struct##Check {                                                                    \
    using Options = ::tron::Layer::Struct;                                                  \
    LIST(TRON_PYTHON_CHECK_MEMBER)                                                          \
  };                                                                                        \
  static_assert(sizeof(Struct##Mirror) == sizeof(::tron::Layer::Struct),                    \
                "python/src/option_lists.hpp: the list of " #Struct " misses a field (add " \
                "it in declaration order)");

TRON_PYTHON_CHECK_OPTIONS(core, ScheduleOptions, TRON_PYTHON_SCHEDULE_OPTIONS)
TRON_PYTHON_CHECK_OPTIONS(solvers, IlqrOptions, TRON_PYTHON_ILQR_OPTIONS)
TRON_PYTHON_CHECK_OPTIONS(solvers, TronIlqrOptions, TRON_PYTHON_TRON_OPTIONS)
TRON_PYTHON_CHECK_OPTIONS(solvers, AdmmOptions, TRON_PYTHON_ADMM_OPTIONS)
TRON_PYTHON_CHECK_OPTIONS(solvers, AugmentedLagrangianOptions, TRON_PYTHON_AUGMENTED_LAGRANGIAN_OPTIONS)

#undef TRON_PYTHON_CHECK_OPTIONS
#undef TRON_PYTHON_CHECK_MEMBER
#undef TRON_PYTHON_MIRROR_MEMBER

}  // namespace tron::python::option_list_checks

// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Models compiled from SymPy expressions by tron.symbolic: a shared library with a plain C ABI
// (extern "C" functions on raw double arrays, no C++ types cross it), loaded with dlopen, and
// the ocp::Dynamics, SmoothCost, MaxTerm and Constraint adapters that call its functions. No
// Python runs in them: solves of such problems release the GIL.
//
// The ABI (version kCompiledAbi) of one block B of r outputs over z = (x, u) (nz = n + m; a
// terminal block has m = 0), with t the step index, p the constant and pt the step's
// per-step parameters:
//   void B_v(double t, const double* x, const double* u, const double* p, const double* pt,
//            double* out);                           // out (r)
//   void B_vj(..., double* out, double* jac);         // and jac (r x nz, row-major)
//   void B_h(..., const double* w, double* hess);     // hess (nz x nz) = sum_k w_k hess out_k
//   void B_vjh(..., double* out, double* jac, double* hess);   // costs: all three, w = 1
// the discrete dynamics (python/tron/symbolic_integrator.inc, dt passed as h)
//   void dynamics_step(t, x, u, p, pt, double h, double* x_next);
//   void dynamics_linearize(..., double h, double* x_next, double* fx, long ldfx, double* fu,
//                           long ldfu);                       // column-major with strides
//   void dynamics_add_second_order(..., double h, const double* w, double* qxx, long, double* qux,
//                                  long, double* quu, long);  // adds sum_i w_i hess x_next,i
// plus `int tron_symbolic_abi(void)` and `const char* tron_symbolic_key(void)` (the cache key
// the library was built for, checked at load).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "tron/ocp/constraints.hpp"
#include "tron/ocp/cost.hpp"
#include "tron/ocp/dynamics.hpp"

namespace tron::python {

/// The version of the generated functions' ABI; tron.symbolic writes the same number.
inline constexpr int kCompiledAbi = 1;

/// A dlopen'ed generated library (closed when the last block using it goes).
class CompiledLibrary {
 public:
  /// Loads `path` and checks its ABI version and key; throws std::runtime_error saying why.
  CompiledLibrary(const std::string& path, const std::string& key);
  ~CompiledLibrary();
  CompiledLibrary(const CompiledLibrary&) = delete;
  CompiledLibrary& operator=(const CompiledLibrary&) = delete;

  /// The address of `name`; throws std::runtime_error when the library lacks it.
  void* symbol(const std::string& name) const;
  const std::string& path() const { return path_; }

 private:
  void* handle_ = nullptr;
  std::string path_;
};

/// Parameter values of one build of a model: `constant` (P) and one row of `per_step` values
/// per step t = 0..T (row t, Q each; steps past the last row use the last one). Immutable:
/// new values make a new object, so a running solve keeps its own.
struct CompiledParameters {
  std::vector<double> constant;
  std::vector<double> per_step;  ///< rows x per_step_size, row-major
  int per_step_size = 0;
  int rows = 0;

  const double* constants() const { return constant.empty() ? nullptr : constant.data(); }
  const double* at(int t) const;
};

/// The functions of one block and its sizes.
struct CompiledBlock {
  using Values = void (*)(double, const double*, const double*, const double*, const double*, double*);
  using ValuesJacobian = void (*)(double, const double*, const double*, const double*, const double*,
                                  double*, double*);
  using Hessian = void (*)(double, const double*, const double*, const double*, const double*,
                           const double*, double*);
  using All = void (*)(double, const double*, const double*, const double*, const double*, double*,
                       double*, double*);

  /// Looks up `name`_v, _vj, _h (when `hessian`) and _vjh (when `all`).
  CompiledBlock(std::shared_ptr<const CompiledLibrary> library, const std::string& name, int rows,
                int nx, int nu, bool hessian, bool all);

  std::shared_ptr<const CompiledLibrary> library;
  std::string name;
  Values values = nullptr;
  ValuesJacobian values_jacobian = nullptr;
  Hessian hessian = nullptr;  ///< null: not generated (affine block, or no second order)
  All all = nullptr;
  int rows = 0;
  int nx = 0;
  int nu = 0;  ///< 0: a function of x alone (terminal blocks)
  int nz() const { return nx + nu; }
  /// "B: built for state size n and control size m, the problem has ..." or "".
  std::string size_mismatch(int state_dim, int control_dim) const;
};

/// Scratch memory of the calling thread, at least `size` doubles (grown, never shrunk): the
/// adapters are const and shared between threads, so their work arrays live here.
double* compiled_scratch(std::size_t size);

/// Dynamics from the generated dynamics_step, dynamics_linearize and (when generated)
/// dynamics_add_second_order: the discrete map itself, or continuous dynamics integrated over
/// dt by the generated code exactly as ocp::Discretization does (symbolic_integrator.inc).
class CompiledDynamics final : public ocp::Dynamics {
 public:
  using Step = void (*)(double, const double*, const double*, const double*, const double*, double, double*);
  using Linearize = void (*)(double, const double*, const double*, const double*, const double*, double,
                             double*, double*, long, double*, long);
  using SecondOrder = void (*)(double, const double*, const double*, const double*, const double*, double,
                               const double*, double*, long, double*, long, double*, long);

  /// Looks the functions up (std::runtime_error when missing); dt is passed to them (ignored
  /// by discrete models).
  CompiledDynamics(std::shared_ptr<const CompiledLibrary> library, int nx, int nu,
                   std::shared_ptr<const CompiledParameters> parameters, double dt, bool second_order,
                   bool linear);

  int state_dim() const override { return nx_; }
  int control_dim() const override { return nu_; }
  void step(int t, const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
            Eigen::Ref<Eigen::VectorXd> x_next) const override;
  void linearize(int t, const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
                 Eigen::Ref<Eigen::VectorXd> x_next, Eigen::Ref<Eigen::MatrixXd> fx,
                 Eigen::Ref<Eigen::MatrixXd> fu) const override;
  bool has_second_order() const override { return second_order_ != nullptr; }
  void add_second_order(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                        const Eigen::Ref<const Eigen::VectorXd>& u,
                        const Eigen::Ref<const Eigen::VectorXd>& weights, Eigen::Ref<Eigen::MatrixXd> qxx,
                        Eigen::Ref<Eigen::MatrixXd> qux, Eigen::Ref<Eigen::MatrixXd> quu) const override;
  bool is_linear() const override { return linear_; }
  std::unique_ptr<ocp::Dynamics> clone() const override;

 private:
  std::shared_ptr<const CompiledLibrary> library_;
  Step step_ = nullptr;
  Linearize linearize_ = nullptr;
  SecondOrder second_order_ = nullptr;
  int nx_, nu_;
  std::shared_ptr<const CompiledParameters> parameters_;
  double dt_;
  bool linear_;
};

/// A smooth cost from a block of one output (its _vjh gives value, gradient and Hessian).
class CompiledSmoothCost final : public ocp::SmoothCost {
 public:
  CompiledSmoothCost(CompiledBlock block, std::shared_ptr<const CompiledParameters> parameters,
                     bool convex_quadratic);
  double value(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
               const Eigen::Ref<const Eigen::VectorXd>& u) const override;
  double add_derivatives(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                         const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> lx,
                         Eigen::Ref<Eigen::VectorXd> lu, Eigen::Ref<Eigen::MatrixXd> lxx,
                         Eigen::Ref<Eigen::MatrixXd> lux, Eigen::Ref<Eigen::MatrixXd> luu) const override;
  bool is_convex_quadratic() const override { return convex_quadratic_; }
  [[nodiscard]] std::string validate(int state_dim, int control_dim, int last_step) const override;
  std::unique_ptr<ocp::SmoothCost> clone() const override;

 private:
  CompiledBlock block_;
  std::shared_ptr<const CompiledParameters> parameters_;
  bool convex_quadratic_;
};

/// A max-term from a block of K >= 2 outputs (the pieces). `l1_index` >= 0 declares it
/// l1_weight |u_l1_index| (found symbolically by tron.symbolic), for ADMM.
class CompiledMaxTerm final : public ocp::MaxTerm {
 public:
  CompiledMaxTerm(CompiledBlock block, std::shared_ptr<const CompiledParameters> parameters, bool affine,
                  int l1_index, double l1_weight);
  int num_pieces() const override { return block_.rows; }
  void values(int t, const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
              Eigen::Ref<Eigen::VectorXd> g) const override;
  void jacobians(int t, const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
                 Eigen::Ref<Eigen::VectorXd> g, Eigen::Ref<Eigen::MatrixXd> gx,
                 Eigen::Ref<Eigen::MatrixXd> gu) const override;
  void add_weighted_hessians(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                             const Eigen::Ref<const Eigen::VectorXd>& u, const Eigen::Ref<const Eigen::VectorXd>& w,
                             Eigen::Ref<Eigen::MatrixXd> lxx, Eigen::Ref<Eigen::MatrixXd> lux,
                             Eigen::Ref<Eigen::MatrixXd> luu) const override;
  bool is_affine() const override { return affine_; }
  bool is_control_l1(int* control_index, double* weight) const override;
  [[nodiscard]] std::string validate(int state_dim, int control_dim, int last_step) const override;
  std::unique_ptr<ocp::MaxTerm> clone() const override;

 private:
  CompiledBlock block_;
  std::shared_ptr<const CompiledParameters> parameters_;
  bool affine_;
  int l1_index_;
  double l1_weight_;
};

/// A side constraint from a block of p rows: c <= 0 or h = 0.
class CompiledConstraint final : public ocp::Constraint {
 public:
  CompiledConstraint(CompiledBlock block, std::shared_ptr<const CompiledParameters> parameters,
                     ocp::ConstraintKind kind, bool affine);
  int dim() const override { return block_.rows; }
  ocp::ConstraintKind kind() const override { return kind_; }
  void values(int t, const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
              Eigen::Ref<Eigen::VectorXd> c) const override;
  void jacobians(int t, const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
                 Eigen::Ref<Eigen::VectorXd> c, Eigen::Ref<Eigen::MatrixXd> cx,
                 Eigen::Ref<Eigen::MatrixXd> cu) const override;
  void add_weighted_hessians(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                             const Eigen::Ref<const Eigen::VectorXd>& u, const Eigen::Ref<const Eigen::VectorXd>& w,
                             Eigen::Ref<Eigen::MatrixXd> lxx, Eigen::Ref<Eigen::MatrixXd> lux,
                             Eigen::Ref<Eigen::MatrixXd> luu) const override;
  bool is_affine() const override { return affine_; }
  [[nodiscard]] std::string validate(int state_dim, int control_dim) const override;
  std::unique_ptr<ocp::Constraint> clone() const override;

 private:
  CompiledBlock block_;
  std::shared_ptr<const CompiledParameters> parameters_;
  ocp::ConstraintKind kind_;
  bool affine_;
};

/// Adds the symmetric nz x nz matrix `h` (column-major; z = (x, u), u of size nu) into the
/// blocks lxx (nx x nx), lux (nu x nx), luu (nu x nu).
void add_hessian_blocks(const double* h, int nx, int nu, Eigen::Ref<Eigen::MatrixXd> lxx,
                        Eigen::Ref<Eigen::MatrixXd> lux, Eigen::Ref<Eigen::MatrixXd> luu);

}  // namespace tron::python

// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The generated library (dlopen), its blocks and parameters, and the adapters of smooth costs,
// max-terms and constraints on its functions (compiled_model.hpp).
#include <dlfcn.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "compiled_model.hpp"

namespace tron::python {

// ---------------------------------------------------------------------------- library

CompiledLibrary::CompiledLibrary(const std::string& path, const std::string& key) : path_(path) {
  // RTLD_LOCAL: the generated symbols of different models share names.
  handle_ = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle_) {
    const char* why = dlerror();
    throw std::runtime_error("cannot load " + path + ": " + (why ? why : "unknown error"));
  }
  try {
    auto abi = reinterpret_cast<int (*)()>(symbol("tron_symbolic_abi"));
    auto library_key = reinterpret_cast<const char* (*)()>(symbol("tron_symbolic_key"));
    if (abi() != kCompiledAbi) {
      throw std::runtime_error(path + ": generated for ABI " + std::to_string(abi()) + ", this tron reads " +
                               std::to_string(kCompiledAbi));
    }
    if (key != library_key()) throw std::runtime_error(path + ": built for another model (key mismatch)");
  } catch (...) {
    dlclose(handle_);
    throw;
  }
}

CompiledLibrary::~CompiledLibrary() {
  if (handle_) dlclose(handle_);
}

void* CompiledLibrary::symbol(const std::string& name) const {
  dlerror();
  void* address = dlsym(handle_, name.c_str());
  if (!address) throw std::runtime_error(path_ + ": no function " + name);
  return address;
}

const double* CompiledParameters::at(int t) const {
  if (rows == 0 || per_step_size == 0) return nullptr;
  const int row = std::clamp(t, 0, rows - 1);
  return per_step.data() + static_cast<std::size_t>(row) * per_step_size;
}

CompiledBlock::CompiledBlock(std::shared_ptr<const CompiledLibrary> library_in, const std::string& name_in,
                             int rows_in, int nx_in, int nu_in, bool with_hessian, bool with_all)
    : library(std::move(library_in)), name(name_in), rows(rows_in), nx(nx_in), nu(nu_in) {
  values = reinterpret_cast<Values>(library->symbol(name + "_v"));
  values_jacobian = reinterpret_cast<ValuesJacobian>(library->symbol(name + "_vj"));
  if (with_hessian) hessian = reinterpret_cast<Hessian>(library->symbol(name + "_h"));
  if (with_all) all = reinterpret_cast<All>(library->symbol(name + "_vjh"));
}

std::string CompiledBlock::size_mismatch(int state_dim, int control_dim) const {
  if (state_dim == nx && (nu == 0 || control_dim == nu)) return {};
  return name + ": built for state size " + std::to_string(nx) + " and control size " +
         std::to_string(nu) + ", the problem has " + std::to_string(state_dim) + " and " +
         std::to_string(control_dim);
}

double* compiled_scratch(std::size_t size) {
  thread_local std::vector<double> buffer;
  if (buffer.size() < size) buffer.resize(std::max(size, 2 * buffer.size()));
  return buffer.data();
}

void add_hessian_blocks(const double* h, int nx, int nu, Eigen::Ref<Eigen::MatrixXd> lxx,
                        Eigen::Ref<Eigen::MatrixXd> lux, Eigen::Ref<Eigen::MatrixXd> luu) {
  const int nz = nx + nu;
  for (int j = 0; j < nx; ++j) {
    for (int i = 0; i < nx; ++i) lxx(i, j) += h[i + nz * j];
  }
  for (int j = 0; j < nx; ++j) {
    for (int i = 0; i < nu; ++i) lux(i, j) += h[nx + i + nz * j];
  }
  for (int j = 0; j < nu; ++j) {
    for (int i = 0; i < nu; ++i) luu(i, j) += h[nx + i + nz * (nx + j)];
  }
}

namespace {

// The x and u arrays a block is called with: a terminal block (nu = 0) never reads u.
const double* control_data(const CompiledBlock& block, const Eigen::Ref<const Eigen::VectorXd>& u) {
  return block.nu > 0 ? u.data() : nullptr;
}

// Copies a row-major rows x nz Jacobian into dx, du: column j of dx / du is output j (max-term
// layout) when `columns`, else row j (constraint layout).
void copy_jacobian(const double* jac, const CompiledBlock& b, bool columns, Eigen::Ref<Eigen::MatrixXd> dx,
                   Eigen::Ref<Eigen::MatrixXd> du) {
  const int nz = b.nz();
  for (int k = 0; k < b.rows; ++k) {
    for (int j = 0; j < b.nx; ++j) (columns ? dx(j, k) : dx(k, j)) = jac[k * nz + j];
    for (int j = 0; j < b.nu; ++j) (columns ? du(j, k) : du(k, j)) = jac[k * nz + b.nx + j];
  }
  if (b.nu == 0 && du.size() > 0) du.setZero();
}

}  // namespace

// ---------------------------------------------------------------------------- smooth cost

CompiledSmoothCost::CompiledSmoothCost(CompiledBlock block, std::shared_ptr<const CompiledParameters> parameters,
                                       bool convex_quadratic)
    : block_(std::move(block)), parameters_(std::move(parameters)), convex_quadratic_(convex_quadratic) {}

double CompiledSmoothCost::value(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                                 const Eigen::Ref<const Eigen::VectorXd>& u) const {
  double f = 0.0;
  block_.values(t, x.data(), control_data(block_, u), parameters_->constants(), parameters_->at(t), &f);
  return f;
}

double CompiledSmoothCost::add_derivatives(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                                           const Eigen::Ref<const Eigen::VectorXd>& u,
                                           Eigen::Ref<Eigen::VectorXd> lx, Eigen::Ref<Eigen::VectorXd> lu,
                                           Eigen::Ref<Eigen::MatrixXd> lxx, Eigen::Ref<Eigen::MatrixXd> lux,
                                           Eigen::Ref<Eigen::MatrixXd> luu) const {
  const int nz = block_.nz();
  double* gradient = compiled_scratch(static_cast<std::size_t>(nz) * (nz + 1));
  double* hessian = gradient + nz;
  double f = 0.0;
  block_.all(t, x.data(), control_data(block_, u), parameters_->constants(), parameters_->at(t), &f, gradient,
             hessian);
  for (int i = 0; i < block_.nx; ++i) lx[i] += gradient[i];
  for (int i = 0; i < block_.nu; ++i) lu[i] += gradient[block_.nx + i];
  add_hessian_blocks(hessian, block_.nx, block_.nu, lxx, lux, luu);
  return f;
}

std::string CompiledSmoothCost::validate(int state_dim, int control_dim, int) const {
  return block_.size_mismatch(state_dim, control_dim);
}

std::unique_ptr<ocp::SmoothCost> CompiledSmoothCost::clone() const {
  return std::make_unique<CompiledSmoothCost>(*this);
}

// ---------------------------------------------------------------------------- max-term

CompiledMaxTerm::CompiledMaxTerm(CompiledBlock block, std::shared_ptr<const CompiledParameters> parameters,
                                 bool affine, int l1_index, double l1_weight)
    : block_(std::move(block)),
      parameters_(std::move(parameters)),
      affine_(affine),
      l1_index_(l1_index),
      l1_weight_(l1_weight) {}

void CompiledMaxTerm::values(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                             const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> g) const {
  block_.values(t, x.data(), control_data(block_, u), parameters_->constants(), parameters_->at(t), g.data());
}

void CompiledMaxTerm::jacobians(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                                const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> g,
                                Eigen::Ref<Eigen::MatrixXd> gx, Eigen::Ref<Eigen::MatrixXd> gu) const {
  double* jac = compiled_scratch(static_cast<std::size_t>(block_.rows) * block_.nz());
  block_.values_jacobian(t, x.data(), control_data(block_, u), parameters_->constants(), parameters_->at(t),
                         g.data(), jac);
  copy_jacobian(jac, block_, true, gx, gu);
}

void CompiledMaxTerm::add_weighted_hessians(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                                            const Eigen::Ref<const Eigen::VectorXd>& u,
                                            const Eigen::Ref<const Eigen::VectorXd>& w,
                                            Eigen::Ref<Eigen::MatrixXd> lxx, Eigen::Ref<Eigen::MatrixXd> lux,
                                            Eigen::Ref<Eigen::MatrixXd> luu) const {
  if (affine_ || !block_.hessian) return;
  const int nz = block_.nz();
  double* hess = compiled_scratch(static_cast<std::size_t>(nz) * nz);
  block_.hessian(t, x.data(), control_data(block_, u), parameters_->constants(), parameters_->at(t), w.data(),
                 hess);
  add_hessian_blocks(hess, block_.nx, block_.nu, lxx, lux, luu);
}

bool CompiledMaxTerm::is_control_l1(int* control_index, double* weight) const {
  if (l1_index_ < 0) return false;
  if (control_index) *control_index = l1_index_;
  if (weight) *weight = l1_weight_;
  return true;
}

std::string CompiledMaxTerm::validate(int state_dim, int control_dim, int) const {
  return block_.size_mismatch(state_dim, control_dim);
}

std::unique_ptr<ocp::MaxTerm> CompiledMaxTerm::clone() const { return std::make_unique<CompiledMaxTerm>(*this); }

// ---------------------------------------------------------------------------- constraint

CompiledConstraint::CompiledConstraint(CompiledBlock block, std::shared_ptr<const CompiledParameters> parameters,
                                       ocp::ConstraintKind kind, bool affine)
    : block_(std::move(block)), parameters_(std::move(parameters)), kind_(kind), affine_(affine) {}

void CompiledConstraint::values(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                                const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> c) const {
  block_.values(t, x.data(), control_data(block_, u), parameters_->constants(), parameters_->at(t), c.data());
}

void CompiledConstraint::jacobians(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                                   const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> c,
                                   Eigen::Ref<Eigen::MatrixXd> cx, Eigen::Ref<Eigen::MatrixXd> cu) const {
  double* jac = compiled_scratch(static_cast<std::size_t>(block_.rows) * block_.nz());
  block_.values_jacobian(t, x.data(), control_data(block_, u), parameters_->constants(), parameters_->at(t),
                         c.data(), jac);
  copy_jacobian(jac, block_, false, cx, cu);
}

void CompiledConstraint::add_weighted_hessians(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                                               const Eigen::Ref<const Eigen::VectorXd>& u,
                                               const Eigen::Ref<const Eigen::VectorXd>& w,
                                               Eigen::Ref<Eigen::MatrixXd> lxx, Eigen::Ref<Eigen::MatrixXd> lux,
                                               Eigen::Ref<Eigen::MatrixXd> luu) const {
  if (affine_ || !block_.hessian) return;
  const int nz = block_.nz();
  double* hess = compiled_scratch(static_cast<std::size_t>(nz) * nz);
  block_.hessian(t, x.data(), control_data(block_, u), parameters_->constants(), parameters_->at(t), w.data(),
                 hess);
  add_hessian_blocks(hess, block_.nx, block_.nu, lxx, lux, luu);
}

std::string CompiledConstraint::validate(int state_dim, int control_dim) const {
  return block_.size_mismatch(state_dim, control_dim);
}

std::unique_ptr<ocp::Constraint> CompiledConstraint::clone() const {
  return std::make_unique<CompiledConstraint>(*this);
}

}  // namespace tron::python

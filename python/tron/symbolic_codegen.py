# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the tron authors
"""C++ source for tron.symbolic: each block of a model (dynamics, a cost, a max-term, a
constraint) becomes extern "C" functions on raw double arrays (the ABI of
python/src/compiled_model.hpp) whose bodies are SymPy's exact derivatives with common
subexpressions eliminated (sympy.cse). Floats are printed so that they read back as the same
double; integer powers become products."""
import hashlib
import pathlib

import sympy as sp
from sympy.printing.cxx import CXX17CodePrinter

ABI = 1
#: The generated code's format (the cache key also hashes this module's text).
CODEGEN_VERSION = 1
KEY_PLACEHOLDER = "@TRON_SYMBOLIC_KEY@"

_ARGS = "double t, const double* x, const double* u, const double* p, const double* pt"


class _Printer(CXX17CodePrinter):
    """SymPy's C++17 printer with the model's symbols mapped to array entries, floats printed
    exactly (repr of the double) and integer powers as products."""

    def __init__(self, names):
        super().__init__()
        self._names = names

    def _print_Symbol(self, expr):
        name = self._names.get(expr)
        if name is None:
            if expr.name.startswith("tcse"):
                return expr.name
            raise ValueError(f"symbol '{expr}' is neither a state, a control nor a parameter")
        return name

    _print_Dummy = _print_Symbol

    def _print_Float(self, expr):
        text = repr(float(expr))
        if text in ("inf", "-inf", "nan"):
            raise ValueError(f"non-finite constant {expr}")
        return text if any(c in text for c in ".e") else text + ".0"

    def _print_Pow(self, expr):
        base, exp = expr.args
        if exp.is_Integer and 2 <= abs(int(exp)) <= 8:
            b = self.parenthesize(base, 1000)  # a factor: always parenthesised if compound
            product = "*".join([b] * abs(int(exp)))
            return f"({product})" if exp > 0 else f"(1.0/({product}))"
        if exp == -1:
            return f"(1.0/{self.parenthesize(base, 1000)})"
        if exp == sp.Rational(1, 2):
            return f"std::sqrt({self._print(base)})"
        if exp == -sp.Rational(1, 2):
            return f"(1.0/std::sqrt({self._print(base)}))"
        return f"std::pow({self._print(base)}, {self._print(exp)})"


def _body(outputs, names, what, prefix="tcse"):
    """C++ statements for `outputs`, a list of (target string, expression), after cse."""
    printer = _Printer(names)
    targets = [target for target, _ in outputs]
    exprs = [sp.sympify(e) for _, e in outputs]
    replacements, reduced = sp.cse(exprs, symbols=sp.numbered_symbols(prefix), order="none")
    def code(expr):
        try:
            text = printer.doprint(expr)
        except (ValueError, TypeError, NotImplementedError) as error:
            raise ValueError(f"{what}: cannot generate C++: {error}") from None
        if "Not supported in C++" in text:  # SymPy's marker for what it cannot print
            unsupported = text.split("*/")[1].strip().strip("/* ")
            functions = ", ".join(sorted({str(f.func) for f in sp.sympify(expr).atoms(sp.Function)
                                          if str(f.func) in unsupported}))
            raise ValueError(f"{what}: no C++ for {functions or text.splitlines()[1]} (in "
                             "the expression or its derivatives)")
        return text
    lines = [f"  const double {symbol} = {code(sub)};" for symbol, sub in replacements]
    lines += [f"  {target} = {code(expr)};" for target, expr in zip(targets, reduced)]
    return lines


def _function(name, extra_args, groups, names, what):
    """An extern "C" function whose body computes each group of outputs with its own cse: the
    values always as the _v function computes them, so that values agree to the last bit
    whichever function gave them."""
    args = _ARGS + "".join(", " + a for a in extra_args)
    lines = [f'extern "C" void {name}({args}) {{',
             "  (void)t; (void)x; (void)u; (void)p; (void)pt;"]
    for k, outputs in enumerate(groups):
        lines += _body(outputs, names, what, prefix=f"tcse{k}_")
    lines.append("}")
    return "\n".join(lines)


def _hessian_outputs(hessian, target):
    """The lower triangle of a symmetric nz x nz matrix, each entry written to (i, j) and (j, i)."""
    nz = hessian.shape[0]
    outputs = []
    for i in range(nz):
        for j in range(i + 1):
            entry = hessian[i, j]
            if i == j:
                outputs.append((f"{target}[{i * nz + j}]", entry))
            else:
                outputs.append((f"{target}[{i * nz + j}] = {target}[{j * nz + i}]", entry))
    return outputs


def block_source(block, names):
    """The functions of one block: B_v and B_vj; B_h (the weighted Hessian) when the block has
    one, or for a cost B_vjh (value, gradient and Hessian together).

    block: a symbolic_model.Block (name, what, exprs, z, jacobian, hessian, weights, is_cost)."""
    name, exprs, z = block.name, block.exprs, block.z
    nz = len(z)
    jac = block.jacobian
    values = [(f"out[{k}]", e) for k, e in enumerate(exprs)]
    jacobian = [(f"jac[{k * nz + j}]", jac[k, j]) for k in range(len(exprs)) for j in range(nz)]
    parts = [_function(f"{name}_v", ["double* out"], [values], names, block.what),
             _function(f"{name}_vj", ["double* out", "double* jac"], [values, jacobian], names,
                       block.what)]
    if block.is_cost:
        parts.append(_function(f"{name}_vjh", ["double* out", "double* jac", "double* hess"],
                               [values, jacobian + _hessian_outputs(block.hessian, "hess")], names,
                               block.what))
    elif block.hessian is not None:
        weights = dict(names)
        weights.update({w: f"w[{k}]" for k, w in enumerate(block.weights)})
        parts.append(_function(f"{name}_h", ["const double* w", "double* hess"],
                               [_hessian_outputs(block.hessian, "hess")], weights, block.what))
    return "\n\n".join(parts)


INTEGRATOR_CODES = {"discrete": "kDiscrete", "euler": "kEuler", "rk3": "kRk3", "rk4": "kRk4"}


def generator_digest():
    """SHA-256 of this module and of symbolic_integrator.inc: part of every cache key, so that a
    change of the generator rebuilds the libraries it made."""
    here = pathlib.Path(__file__)
    data = here.read_bytes() + here.with_name("symbolic_integrator.inc").read_bytes()
    return hashlib.sha256(data).hexdigest()


def integrator_source():
    """The C++ text that makes the dynamics block discrete (symbolic_integrator.inc)."""
    return (pathlib.Path(__file__).with_name("symbolic_integrator.inc")).read_text()


def _sparse_products(jacobian, n, nz):
    """jac_times (dk = J_x dp + [0 J_u], row-major n x nz) and jac_transpose_times (out = J_x' mu)
    with the Jacobian's structural zeros and ones left out: the chain rule through the stages
    costs what f's sparsity allows."""
    def entry(i, l):
        value = jacobian[i, l]
        return None if value == 0 else ("" if value == 1 else f"jac[{i * nz + l}]*")
    lines = ["inline void jac_times(const double* jac, const double* dp, double* dk) {",
             "  (void)jac; (void)dp;"]
    for i in range(n):
        for c in range(nz):
            terms = [f"{entry(i, l)}dp[{l * nz + c}]" for l in range(n) if entry(i, l) is not None]
            if c >= n and jacobian[i, c] != 0:
                terms.append(f"jac[{i * nz + c}]")
            lines.append(f"  dk[{i * nz + c}] = {' + '.join(terms) or '0.0'};")
    lines += ["}", "inline void jac_transpose_times(const double* jac, const double* mu, double* out) {",
              "  (void)jac; (void)mu;"]
    for l in range(n):
        terms = [f"{entry(i, l)}mu[{i}]" for i in range(n) if entry(i, l) is not None]
        lines.append(f"  out[{l}] = {' + '.join(terms) or '0.0'};")
    lines.append("}")
    return lines


def library_source(model_name, blocks, names, integrator, n, m, second_order):
    """The whole translation unit: the ABI and key functions, every block's functions and the
    discrete dynamics (dynamics_step, dynamics_linearize, dynamics_add_second_order) of the
    `integrator` ('discrete', 'euler', 'rk3', 'rk4'). blocks[0] is the dynamics."""
    header = [
        f"// Generated by tron.symbolic for the model '{model_name}' (codegen {CODEGEN_VERSION}).",
        "#include <cmath>",
        "",
        f'extern "C" int tron_symbolic_abi(void) {{ return {ABI}; }}',
        f'extern "C" const char* tron_symbolic_key(void) {{ return "{KEY_PLACEHOLDER}"; }}',
        "",
    ]
    body = [block_source(block, names) for block in blocks]
    constants = [
        "namespace {",
        "constexpr int kDiscrete = 0, kEuler = 1, kRk3 = 2, kRk4 = 3;",
        f"constexpr int kIntegrator = {INTEGRATOR_CODES[integrator]};",
        f"constexpr int kN = {n}, kM = {m};",
        *_sparse_products(blocks[0].jacobian, n, n + m),
        "}  // namespace",
        f"#define TRON_SYMBOLIC_SECOND_ORDER {1 if second_order else 0}",
    ]
    return ("\n".join(header) + "\n\n".join(body) + "\n\n" + "\n".join(constants) + "\n" +
            integrator_source())

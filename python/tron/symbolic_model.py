# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the tron authors
"""The checked, normalised form of a tron.symbolic model: its symbols, its blocks (dynamics,
costs, max-terms, constraints) with exact first and second derivatives, what is structurally
known about each (affine, linear, an L1 control term, a convex quadratic), and the text its
cache key is hashed from. Every check raises ValueError naming the expression."""
import hashlib
import math

import numpy as np
import sympy as sp

from . import symbolic_codegen as codegen

INTEGRATORS = ("euler", "rk3", "rk4")


class Constraint:
    """Rows c(t, x, u) <= 0 (`equality` False) or h(t, x, u) = 0 of a symbolic model, applied
    at t = first_step..T-1 (stage constraints; terminal ones apply at T). With `penalty` = w > 0
    the rows are not constraints for the augmented Lagrangian but exact-penalty max-terms
    w max(0, c_r) / w |h_r| of the cost, which TRON smooths like any other max-term."""

    def __init__(self, exprs, equality, first_step=0, penalty=None):
        if isinstance(exprs, (sp.MatrixBase, list, tuple)):
            self.exprs = list(sp.Matrix(exprs)) if isinstance(exprs, sp.MatrixBase) else list(exprs)
        else:
            self.exprs = [exprs]
        self.equality = bool(equality)
        if isinstance(first_step, bool) or not isinstance(first_step, (int, np.integer)) \
                or first_step < 0:
            raise ValueError(f"first_step: expected an int >= 0, got {first_step!r}")
        self.first_step = int(first_step)
        if penalty is not None and not (isinstance(penalty, (int, float)) and
                                        math.isfinite(penalty) and penalty > 0):
            raise ValueError(f"penalty: expected a finite weight > 0 or None, got {penalty!r}")
        self.penalty = None if penalty is None else float(penalty)

    def __repr__(self):
        kind = "equality" if self.equality else "inequality"
        return f"tron.symbolic.{kind}({self.exprs}, first_step={self.first_step})"


def _scan(expr):
    """(free symbols, has a non-finite number, has an undefined function or an unevaluated
    derivative or integral) of expr, in one walk of its graph (each shared node once)."""
    seen, symbols = set(), set()
    nonfinite = undefined = False
    stack = [expr]
    while stack:
        e = stack.pop()
        if e in seen:
            continue
        seen.add(e)
        if e.is_Symbol:
            symbols.add(e)
        elif e.is_Number:
            nonfinite = nonfinite or e in (sp.nan, sp.oo, -sp.oo, sp.zoo) or \
                (e.is_Float and not math.isfinite(float(e)))
        elif e in (sp.zoo, sp.oo, -sp.oo, sp.nan):
            nonfinite = True
        elif isinstance(e, (sp.core.function.AppliedUndef, sp.Derivative, sp.Integral)):
            undefined = True
        stack.extend(a for a in e.args if isinstance(a, sp.Basic))
    return symbols, nonfinite, undefined


def polynomial_degree(expr, z):
    """The total degree of expr as a polynomial in the symbols z (other symbols and functions
    of them are coefficients), or None when it is not one. A walk of the expression's graph,
    each shared subexpression once: far cheaper than sympy.Poly, which matters for loading
    cached models quickly."""
    variables = set(z)
    memo = {}

    def degree(e):
        if e in memo:
            return memo[e]
        if e.is_Symbol:
            d = 1 if e in variables else 0
        elif e.is_Number or not e.args:
            d = 0
        else:
            parts = [degree(a) for a in e.args]
            if e.is_Add:
                d = None if None in parts else max(parts)
            elif e.is_Mul:
                d = None if None in parts else sum(parts)
            elif e.is_Pow and e.exp.is_Integer and e.exp >= 0:
                d = None if parts[0] is None else parts[0] * int(e.exp)
            else:  # a function, a non-integer power, a Piecewise: polynomial only if constant
                d = 0 if all(p == 0 for p in parts) else None
        memo[e] = d
        return d

    return degree(expr)


def structural_digest(exprs):
    """SHA-256 of a list of expressions' trees (node types, atoms by srepr), each shared
    subexpression hashed once: the same expressions give the same digest in every process
    (unlike hash()), in time linear in the expression graph (srepr of the whole tree can take
    seconds on a large model)."""
    memo = {}

    def digest(e):
        if e in memo:
            return memo[e]
        if not e.args:
            text = sp.srepr(e)
        else:
            text = type(e).__name__ + "(" + ",".join(digest(a) for a in e.args) + ")"
        memo[e] = hashlib.sha256(text.encode()).hexdigest()[:32]
        return memo[e]

    return hashlib.sha256(",".join(digest(sp.sympify(e)) for e in exprs).encode()).hexdigest()


class Block:
    """One generated block: `exprs` over z (the states, then the controls unless terminal),
    whether it is affine in z and whether a Hessian is generated (a cost's own; else
    sum_k w_k hess exprs_k). The derivatives themselves are taken only when the code is
    generated (derive()): a model found in the cache is loaded without them."""

    def __init__(self, name, what, exprs, z, is_cost=False, hessian=True, always=False):
        self.name, self.what, self.exprs, self.z, self.is_cost = name, what, exprs, z, is_cost
        degrees = [polynomial_degree(e, z) for e in exprs]
        self.affine = all(d is not None and d <= 1 for d in degrees)
        self.quadratic = all(d is not None and d <= 2 for d in degrees)
        # A Hessian of affine rows is zero: not generated, unless `always` (the dynamics).
        self.has_hessian = is_cost or (hessian and (always or not self.affine))
        self.jacobian = self.hessian = self.weights = None

    def derive(self):
        """The Jacobian (rows x nz) and, when has_hessian, the Hessian (nz x nz)."""
        if self.jacobian is not None:
            return self
        z = self.z
        self.jacobian = sp.Matrix(self.exprs).jacobian(z)
        if self.is_cost:
            self.hessian = sp.Matrix(list(self.jacobian.row(0))).jacobian(z)
        elif self.has_hessian:
            self.weights = [sp.Dummy(f"w{k}") for k in range(len(self.exprs))]
            self.hessian = (self.jacobian.T * sp.Matrix(self.weights)).jacobian(z)
        return self


def _symbols(value, what):
    """A list of distinct sympy Symbols from a Symbol, a sequence or a Matrix of them."""
    if isinstance(value, sp.Symbol):
        items = [value]
    elif isinstance(value, sp.MatrixBase):
        items = list(value)
    elif isinstance(value, (list, tuple)):
        items = list(value)
    else:
        raise ValueError(f"{what}: expected SymPy symbols (a Symbol, a list or a Matrix), got "
                         f"{type(value).__name__}")
    for item in items:
        if not isinstance(item, sp.Symbol):
            raise ValueError(f"{what}: '{item}' is not a SymPy Symbol")
    return items


def _shape(value):
    if isinstance(value, sp.Symbol):
        return ()
    if isinstance(value, sp.MatrixBase):
        return (value.rows,) if value.cols == 1 else (value.rows, value.cols)
    return (len(value),)


class ParameterSet:
    """Named parameters, each a Symbol or an array of them, flattened in order."""

    def __init__(self, parameters, what):
        self.names, self.shapes, self.slices, self.symbols = [], [], [], []
        for name, value in (parameters or {}).items():
            if not isinstance(name, str) or not name.isidentifier():
                raise ValueError(f"{what}: parameter names must be identifiers, got {name!r}")
            symbols = _symbols(value, f"{what}['{name}']")
            self.names.append(name)
            self.shapes.append(_shape(value))
            self.slices.append(slice(len(self.symbols), len(self.symbols) + len(symbols)))
            self.symbols += symbols

    def __len__(self):
        return len(self.symbols)

    def values(self, given, defaults, what, rows=None):
        """The flat values (rows=None) or a (rows, size) array (per-step parameters, each given
        either for every step or once for all); ValueError naming a missing, misshapen or
        non-finite value, or an unknown name."""
        given = dict(given or {})
        unknown = set(given) - set(self.names) - set(defaults or {})
        if unknown:
            raise ValueError(f"{what}: unknown parameter '{sorted(unknown)[0]}' (parameters: "
                             f"{', '.join(self.names) or 'none'})")
        out = np.zeros((rows if rows is not None else 1, len(self.symbols)))
        for name, shape, part in zip(self.names, self.shapes, self.slices):
            if name in given:
                value = given[name]
            elif defaults and name in defaults:
                value = defaults[name]
            else:
                raise ValueError(f"{what}: parameter '{name}' has no value")
            array = np.asarray(value, dtype=float) if not isinstance(value, sp.Basic) \
                else np.asarray(float(value))
            size = part.stop - part.start
            if rows is not None and array.shape[:1] == (rows,) and array[0].size == size:
                block = array.reshape(rows, size)
            elif array.size == size and array.shape in (shape, (size,)):
                block = np.broadcast_to(array.reshape(1, size), out[:, part].shape)
            else:
                expected = shape if rows is None else f"{shape} or ({rows}, ...)"
                raise ValueError(f"{what}['{name}']: expected shape {expected}, got "
                                 f"{array.shape}")
            if not np.all(np.isfinite(block)):
                raise ValueError(f"{what}['{name}']: entries must be finite")
            out[:, part] = block
        return out[0] if rows is None else out


class ModelSpec:
    """What tron.symbolic.Model checked and derived: the symbol table, the blocks and flags."""

    def __init__(self, states, controls, parameters, per_step, time, name):
        self.name = name
        self.states = _symbols(states, "states")
        self.controls = _symbols(controls, "controls")
        if not self.states:
            raise ValueError("states: a model needs at least one state")
        if not self.controls:
            raise ValueError("controls: a model needs at least one control")
        self.parameters = ParameterSet(parameters, "parameters")
        self.per_step = ParameterSet(per_step, "per_step_parameters")
        self.time = time
        if time is not None and not isinstance(time, sp.Symbol):
            raise ValueError(f"time: expected a SymPy Symbol or None, got {time!r}")
        everything = self.states + self.controls + self.parameters.symbols + \
            self.per_step.symbols + ([time] if time is not None else [])
        seen = set()
        for symbol in everything:
            if symbol in seen:
                raise ValueError(f"symbol '{symbol}' is declared twice (states, controls, "
                                 "parameters and time must be distinct)")
            seen.add(symbol)
        self.names = {s: f"x[{k}]" for k, s in enumerate(self.states)}
        self.names.update({s: f"u[{k}]" for k, s in enumerate(self.controls)})
        self.names.update({s: f"p[{k}]" for k, s in enumerate(self.parameters.symbols)})
        self.names.update({s: f"pt[{k}]" for k, s in enumerate(self.per_step.symbols)})
        if time is not None:
            self.names[time] = "t"
        self.blocks = []

    # ------------------------------------------------------------------ checks

    def expression(self, value, what, terminal=False):
        """`value` as a checked scalar SymPy expression of the model's symbols."""
        if isinstance(value, str):
            raise ValueError(f"{what}: expected a SymPy expression, got the string {value!r}")
        try:
            expr = sp.sympify(value)
        except (sp.SympifyError, TypeError) as error:
            raise ValueError(f"{what}: not a SymPy expression ({error})") from None
        if not isinstance(expr, sp.Expr) or isinstance(expr, sp.MatrixBase) or \
                getattr(expr, "shape", ()) != ():
            raise ValueError(f"{what}: expected a scalar expression, got {expr!r}")
        symbols, nonfinite, undefined = _scan(expr)
        if nonfinite:
            raise ValueError(f"{what}: non-finite constant in {expr}")
        if undefined:
            raise ValueError(f"{what}: undefined function or unevaluated operation in {expr}")
        for symbol in sorted(symbols, key=str):
            if symbol not in self.names:
                raise ValueError(f"{what}: symbol '{symbol}' in {expr} is neither a state, a "
                                 "control nor a parameter (nor the time symbol)")
            if terminal and symbol in self.controls:
                raise ValueError(f"{what}: {expr} depends on the control '{symbol}' (terminal "
                                 "parts are functions of the state and parameters only)")
        return expr

    def expressions(self, values, count, what, terminal=False):
        if isinstance(values, sp.MatrixBase):
            values = list(values)
        elif not isinstance(values, (list, tuple)):
            raise ValueError(f"{what}: expected a list of expressions, got {type(values).__name__}")
        if count is not None and len(values) != count:
            raise ValueError(f"{what}: expected {count} expressions, got {len(values)}")
        return [self.expression(v, f"{what}[{k}]", terminal) for k, v in enumerate(values)]

    # ------------------------------------------------------------------ blocks

    def z(self, terminal):
        return list(self.states) if terminal else list(self.states) + list(self.controls)

    def add_block(self, name, what, exprs, terminal, is_cost=False, hessian=True, always=False):
        block = Block(name, what, exprs, self.z(terminal), is_cost, hessian, always)
        self.blocks.append(block)
        return block

    def fixed(self, expr_or_matrix):
        """True when nothing in it varies with the step: no time symbol, no per-step parameter."""
        symbols = expr_or_matrix.free_symbols
        varying = set(self.per_step.symbols) | ({self.time} if self.time is not None else set())
        return not (symbols & varying)

    def l1_control(self, block):
        """(i, weight expression) when the block's pieces are (a u_i, -a u_i) with `a` free of
        states, controls and time (the weight; its sign is checked at the parameter values),
        else None."""
        if len(block.exprs) != 2 or not block.affine:
            return None
        g0, g1 = block.exprs
        if sp.expand(g0 + g1) != 0:
            return None
        for i, ui in enumerate(self.controls):
            a = sp.diff(g0, ui)
            if a != 0 and sp.expand(g0 - a * ui) == 0 and self.fixed(sp.Matrix([a])) and \
                    not (a.free_symbols & set(self.z(False))):
                return i, a
        return None

    def source(self, integrator, second_order):
        for block in self.blocks:
            block.derive()
        return codegen.library_source(self.name, self.blocks, self.names, integrator,
                                      len(self.states), len(self.controls), second_order)

    def spec_text(self, extra):
        """The canonical text of everything the generated code depends on (hashed into the
        cache key): the symbol table, the blocks' expressions (srepr) and options."""
        parts = [f"abi {codegen.ABI} codegen {codegen.CODEGEN_VERSION} sympy {sp.__version__}",
                 "generator " + codegen.generator_digest(),
                 "states " + sp.srepr(self.states), "controls " + sp.srepr(self.controls),
                 "parameters " + sp.srepr(self.parameters.symbols),
                 "per_step " + sp.srepr(self.per_step.symbols),
                 "time " + sp.srepr(self.time), extra]
        for block in self.blocks:
            parts.append(f"block {block.name} cost={block.is_cost} hessian="
                         f"{block.has_hessian} " + structural_digest(block.exprs))
        return "\n".join(parts)

    def spec_hash(self, extra):
        return hashlib.sha256(self.spec_text(extra).encode()).hexdigest()

# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the tron authors
"""Models written as SymPy expressions, compiled once to C++ and called by the solvers directly.

A Model holds the dynamics (continuous, integrated by Euler, RK3 or RK4 exactly as the C++
ocp::Discretization does, or discrete), the stage and terminal smooth costs, max-term pieces
and constraints, as expressions of the states, the controls, parameters (values set per
problem, changeable without recompiling) and optionally the step index. tron derives exact
first and second derivatives, generates C++ with common subexpressions eliminated, compiles it
into a shared library cached on disk (see symbolic_build) and loads it into C++ adapters: a
solve of a symbolic problem runs without Python and without the GIL.

    import sympy as sp
    from tron import symbolic
    p, v, a = sp.symbols("p v a")
    model = symbolic.Model(states=[p, v], controls=[a], continuous=[v, a], dt=0.1,
                           stage_cost=0.1 * a**2, terminal_cost=10 * (p - 1)**2 + v**2,
                           stage_max_terms=[[a, -a]])           # |a|
    problem = model.problem(horizon=50, x0=[0.0, 0.0])
    result = tron.solve(problem)

docs/python.md has the whole story and examples.
"""
import numpy as np
import sympy as sp

from . import _tron
from . import symbolic_build as _build
from .symbolic_build import CompilerNotFound, cache_info, reset_cache_info  # noqa: F401
from .symbolic_model import INTEGRATORS, Constraint, ModelSpec

__all__ = ["Model", "Problem", "inequality", "equality", "CompilerNotFound", "cache_info",
           "reset_cache_info"]


def inequality(exprs, first_step=0, penalty=None):
    """Rows c(t, x, u) <= 0 (an expression or a list of them) for Model's stage_constraints
    (applied at t = first_step..T-1; 1 for rows of the state alone, x_0 being fixed) or
    terminal_constraints. penalty=w turns every row into the exact-penalty max-term
    w max(0, c_r) of the cost instead (TRON handles it natively; exact for w above the row's
    multiplier)."""
    return Constraint(exprs, equality=False, first_step=first_step, penalty=penalty)


def equality(exprs, first_step=0, penalty=None):
    """Rows h(t, x, u) = 0, as inequality(); penalty=w gives the max-terms w |h_r|."""
    return Constraint(exprs, equality=True, first_step=first_step, penalty=penalty)


def _sum(value):
    if isinstance(value, (list, tuple)):
        return sp.Add(*[sp.sympify(v) for v in value]) if value else sp.Integer(0)
    return value


class Model:
    """A trajectory model in SymPy, compiled to C++ on first use (see the module docstring).

    states, controls: lists (or Matrices) of SymPy Symbols x (n) and u (m).
    continuous: n expressions xdot = f(x, u) with dt > 0 and integrator 'euler', 'rk3' or
      'rk4' (default); or dynamics: n expressions x_{t+1} = F(x, u) (discrete). Exactly one.
    stage_cost: l(x, u) (an expression or a list of them, summed; 0: none); terminal_cost:
      l_T(x).
    stage_max_terms, terminal_max_terms: lists of max-terms, each a list of >= 2 pieces:
      max(pieces) is added to the cost ([a*u, -a*u] is a|u|; [0, h] the hinge max(0, h)).
    stage_constraints, terminal_constraints: lists of inequality() / equality().
    parameters: {name: Symbol or list/Matrix of Symbols}, values given per problem;
      per_step_parameters: the same with one value per step t = 0..T (a reference trajectory);
      defaults: {name: value} for either.
    time: a Symbol standing for the step index t (0..T), or None.
    second_order: also generate the dynamics' second derivatives (DDP: inner
      {"second_order_dynamics": True}); False saves code generation time on large models.
    name: names the cache files.

    Bad input raises ValueError naming the expression: wrong counts, a max-term of fewer than
    two pieces, non-finite constants, undefined functions, a symbol that is neither a state, a
    control, a parameter nor the time symbol, a terminal part that depends on a control.
    Model objects pickle (with their generated source, so a worker process does not repeat
    the symbolic work)."""

    def __init__(self, states, controls, *, continuous=None, dynamics=None, dt=None,
                 integrator="rk4", stage_cost=0, terminal_cost=0, stage_max_terms=(),
                 terminal_max_terms=(), stage_constraints=(), terminal_constraints=(),
                 parameters=None, per_step_parameters=None, defaults=None, time=None,
                 second_order=True, name="model"):
        self._arguments = dict(
            states=states, controls=controls, continuous=continuous, dynamics=dynamics, dt=dt,
            integrator=integrator, stage_cost=stage_cost, terminal_cost=terminal_cost,
            stage_max_terms=stage_max_terms, terminal_max_terms=terminal_max_terms,
            stage_constraints=stage_constraints, terminal_constraints=terminal_constraints,
            parameters=parameters, per_step_parameters=per_step_parameters, defaults=defaults,
            time=time, second_order=second_order, name=name)
        self._setup(self._arguments, source=None)

    # ------------------------------------------------------------------ construction

    def _setup(self, a, source):
        if not isinstance(a["name"], str):
            raise ValueError(f"name: expected a str, got {a['name']!r}")
        spec = ModelSpec(a["states"], a["controls"], a["parameters"], a["per_step_parameters"],
                         a["time"], a["name"])
        n, m = len(spec.states), len(spec.controls)
        self._dynamics_flags(spec, a, n)
        self._costs(spec, a)
        self._constraint_blocks(spec, a)
        self.defaults = dict(a["defaults"] or {})
        unknown = set(self.defaults) - set(spec.parameters.names) - set(spec.per_step.names)
        if unknown:
            raise ValueError(f"defaults: unknown parameter '{sorted(unknown)[0]}'")
        self.spec, self.name = spec, a["name"]
        self.state_dim, self.control_dim = n, m
        self._spec_hash = spec.spec_hash(
            f"second_order {bool(a['second_order'])} integrator {self.integrator}")
        self._source = source
        self._libraries = {}

    def _dynamics_flags(self, spec, a, n):
        if (a["continuous"] is None) == (a["dynamics"] is None):
            raise ValueError("dynamics: give exactly one of continuous= (xdot = f(x, u), with dt "
                             "and integrator) and dynamics= (x_next = F(x, u))")
        if a["continuous"] is not None:
            if a["integrator"] not in INTEGRATORS:
                raise ValueError(f"integrator: expected one of {', '.join(INTEGRATORS)}, got "
                                 f"{a['integrator']!r}")
            dt = a["dt"]
            if isinstance(dt, bool) or not isinstance(dt, (int, float)) or not np.isfinite(dt) \
                    or dt <= 0:
                raise ValueError(f"dt: expected a finite step > 0 (continuous dynamics), got {dt!r}")
            self.integrator, self.dt = a["integrator"], float(dt)
            exprs = spec.expressions(a["continuous"], n, "continuous")
        else:
            if a["dt"] is not None:
                raise ValueError("dt: only for continuous dynamics (dynamics= is discrete)")
            self.integrator, self.dt = "discrete", 0.0
            exprs = spec.expressions(a["dynamics"], n, "dynamics")
        block = spec.add_block("dynamics", "dynamics", exprs, terminal=False,
                               hessian=bool(a["second_order"]), always=True)
        self._linear = block.affine and spec.fixed(sp.Matrix(exprs))
        self._second_order = block.has_hessian

    def _costs(self, spec, a):
        self._smooth = {}
        for part in ("stage", "terminal"):
            terminal = part == "terminal"
            what = f"{part}_cost"
            expr = spec.expression(_sum(a[what]), what, terminal)
            if expr != 0:
                self._smooth[part] = spec.add_block(what, what, [expr], terminal, is_cost=True)
        self._terms = {"stage": [], "terminal": []}
        for part in ("stage", "terminal"):
            terms = a[f"{part}_max_terms"]
            if not isinstance(terms, (list, tuple)):
                raise ValueError(f"{part}_max_terms: expected a list of max-terms (lists of pieces)")
            for k, pieces in enumerate(terms):
                what = f"{part}_max_terms[{k}]"
                if not isinstance(pieces, (list, tuple, sp.MatrixBase)) or len(pieces) < 2:
                    raise ValueError(f"{what}: a max-term needs a list of at least 2 pieces, got "
                                     f"{pieces!r}")
                exprs = spec.expressions(pieces, None, what, part == "terminal")
                block = spec.add_block(f"{part}_term_{k}", what, exprs, part == "terminal")
                self._terms[part].append((block, spec.l1_control(block) if part == "stage" else None))

    def _constraint_blocks(self, spec, a):
        self._constraints = {"stage": [], "terminal": []}
        for part in ("stage", "terminal"):
            items = a[f"{part}_constraints"]
            if not isinstance(items, (list, tuple)):
                raise ValueError(f"{part}_constraints: expected a list of inequality() / equality()")
            for k, c in enumerate(items):
                what = f"{part}_constraints[{k}]"
                if not isinstance(c, Constraint):
                    raise ValueError(f"{what}: expected tron.symbolic.inequality() or equality(), "
                                     f"got {c!r}")
                if not c.exprs:
                    raise ValueError(f"{what}: no rows")
                exprs = spec.expressions(c.exprs, None, what, part == "terminal")
                block = spec.add_block(f"{part}_constraint_{k}", what, exprs, part == "terminal")
                self._constraints[part].append((block, c))

    # ------------------------------------------------------------------ pickling

    def __getstate__(self):
        return {"arguments": self._arguments, "source": self.source()}

    def __setstate__(self, state):
        self._arguments = state["arguments"]
        self._setup(self._arguments, source=state["source"])

    # ------------------------------------------------------------------ code

    def source(self):
        """The generated C++ (the key left as a placeholder), generated once."""
        if self._source is None:
            self._source = self.spec.source(self.integrator, self._second_order)
            _build.count("generated")
        return self._source

    def compile(self, cache_dir=None, compiler=None, flags=None):
        """Loads the model's library, from the cache when it holds a valid one (see
        symbolic_build), else generating and compiling it. cache_dir: default $TRON_CACHE_DIR
        or ~/.cache/tron; compiler: default $CXX or c++; flags: extra compiler flags (in the
        cache key). Returns the loaded _tron.CompiledLibrary. CompilerNotFound when there is
        no compiler."""
        key = (str(_build.cache_dir(cache_dir)), compiler, tuple(flags or ()))
        if key not in self._libraries:
            library, _ = _build.build(self.name, self._spec_hash, self.source, _tron.CompiledLibrary,
                                      directory=cache_dir, compiler=compiler, flags=flags)
            self._libraries[key] = library
        return self._libraries[key]

    def problem(self, horizon, x0, parameters=None, u0=None, name=None, *, u_min=None,
                u_max=None, cache_dir=None, compiler=None, flags=None):
        """A tron.symbolic.Problem (a tron.Problem) of this model: horizon T, initial state x0,
        parameter values {name: value} (per-step ones (T+1, ...) or one value for every step),
        initial controls u0 (T, m), control bounds u_min, u_max (as tron.Problem)."""
        return Problem(self, horizon, x0, parameters, u0=u0, name=name, u_min=u_min,
                       u_max=u_max, cache_dir=cache_dir, compiler=compiler, flags=flags)

    # ------------------------------------------------------------------ parts

    def parameter_values(self, given, horizon):
        spec = self.spec
        constant = spec.parameters.values(
            {k: v for k, v in (given or {}).items() if k not in spec.per_step.names},
            self.defaults, "parameters")
        per_step = None
        if len(spec.per_step):
            per_step = spec.per_step.values(
                {k: v for k, v in (given or {}).items() if k in spec.per_step.names},
                {k: v for k, v in self.defaults.items() if k in spec.per_step.names},
                "per_step_parameters", rows=horizon + 1)
        unknown = set(given or {}) - set(spec.parameters.names) - set(spec.per_step.names)
        if unknown:
            raise ValueError(f"parameters: unknown parameter '{sorted(unknown)[0]}' (parameters: "
                             f"{', '.join(spec.parameters.names + spec.per_step.names) or 'none'})")
        return constant, per_step

    def _numeric(self, expr, constant):
        """expr (free of states, controls and per-step values) at the constant parameters."""
        values = dict(zip(self.spec.parameters.symbols, constant))
        return float(sp.sympify(expr).subs(values))

    def build(self, parameters, horizon, cache_dir=None, compiler=None, flags=None):
        """The C++ parts for these parameter values: {'dynamics', 'stage_cost',
        'terminal_cost' (tron.Cost, penalties included), 'stage_smooth', 'terminal_smooth'
        (tron.SmoothCost or None), 'stage_max_terms', 'terminal_max_terms' (lists of
        tron.MaxTerm), 'stage_constraints': [(tron.Constraint, first_step)],
        'terminal_constraints': [...]}."""
        library = self.compile(cache_dir, compiler, flags)
        constant, per_step = self.parameter_values(parameters, horizon)
        values = _tron.CompiledParameters(constant, per_step)
        n, m = self.state_dim, self.control_dim
        parts = {"dynamics": library.dynamics(n, m, self.dt, values, second_order=self._second_order,
                                              linear=self._linear)}
        for part in ("stage", "terminal"):
            nu = m if part == "stage" else 0
            smooth = None
            if part in self._smooth:
                block = self._smooth[part]
                smooth = library.smooth_cost(block.name, n, nu, values,
                                             convex_quadratic=self._convex(block, constant))
            terms = []
            for block, l1 in self._terms[part]:
                index, weight = -1, 0.0
                if l1 is not None and self._numeric(l1[1], constant) > 0:
                    index, weight = l1[0], self._numeric(l1[1], constant)
                terms.append(library.max_term(block.name, n, nu, len(block.exprs), values,
                                              affine=block.affine, l1_index=index, l1_weight=weight))
            constraints = []
            for block, c in self._constraints[part]:
                built = library.constraint(block.name, n, nu, len(block.exprs), values,
                                           equality=c.equality, affine=block.affine)
                first = c.first_step if part == "stage" else 0
                if c.penalty is not None:
                    terms += _tron.exact_penalties(built, c.penalty, first)
                else:
                    constraints.append((built, first))
            parts[f"{part}_cost"] = _tron.Cost(smooth=smooth, max_terms=terms)
            parts[f"{part}_smooth"] = smooth
            parts[f"{part}_max_terms"] = terms
            parts[f"{part}_constraints"] = constraints
        return parts

    def _convex(self, block, constant):
        """A cost that is a quadratic with a constant positive semi-definite Hessian."""
        if not block.quadratic or not self.spec.fixed(sp.Matrix(block.exprs)):
            return False
        hessian = sp.hessian(block.exprs[0], block.z)
        values = dict(zip(self.spec.parameters.symbols, constant))
        h = np.array(hessian.subs(values), dtype=float)
        scale = max(1.0, float(np.abs(h).max()))
        return bool(np.linalg.eigvalsh(0.5 * (h + h.T)).min() >= -1e-12 * scale)

    def __repr__(self):
        return (f"<tron.symbolic.Model '{self.name}' n={self.state_dim} m={self.control_dim} "
                f"dynamics={self.integrator}>")


def _rebuild_problem(model, state):
    problem = Problem(model, state["horizon"], state["x0"], state["parameters"], u0=state["u0"],
                      name=state["name"], u_min=state["bounds"][0], u_max=state["bounds"][1],
                      cache_dir=state["cache_dir"], flags=state["flags"])
    if not state["model_constraints"]:
        problem.clear_constraints()
    problem.solver_options = state["solver_options"]
    for constraint, terminal, first_step in state["extra_constraints"]:
        if terminal:
            problem.add_terminal_constraint(constraint)
        else:
            problem.add_stage_constraint(constraint, first_step)
    return problem


class Problem(_tron.Problem):
    """A tron.Problem built from a Model: pass it to tron.solve like any other. Its parameter
    values change with set_parameters() without recompiling; it pickles (the model, its
    source and the problem's data: a worker process loads the cached library or compiles it,
    without the symbolic work)."""

    def __init__(self, model, horizon, x0, parameters=None, u0=None, name=None, *, u_min=None,
                 u_max=None, cache_dir=None, compiler=None, flags=None):
        if not isinstance(model, Model):
            raise TypeError(f"model: expected a tron.symbolic.Model, got {type(model).__name__}")
        if isinstance(horizon, bool) or not isinstance(horizon, (int, np.integer)) or horizon < 1:
            raise ValueError(f"horizon: must be an int >= 1, got {horizon!r}")
        self.model = model
        self._build_options = dict(cache_dir=cache_dir, compiler=compiler, flags=flags)
        self._parameters = dict(parameters or {})
        self._extra = []
        self._model_constraints = True
        parts = model.build(self._parameters, int(horizon), **self._build_options)
        super().__init__(int(horizon), x0, parts["dynamics"], parts["stage_cost"],
                         parts["terminal_cost"], u0, name if name is not None else model.name,
                         u_min=u_min, u_max=u_max)
        self._add_model_constraints(parts)

    def _add_model_constraints(self, parts):
        if not self._model_constraints:
            return
        for constraint, first in parts["stage_constraints"]:
            _tron.Problem.add_stage_constraint(self, constraint, first)
        for constraint, _ in parts["terminal_constraints"]:
            _tron.Problem.add_terminal_constraint(self, constraint)

    @property
    def parameters(self):
        """The parameter values given (defaults not included), as a dict."""
        return dict(self._parameters)

    def set_parameters(self, **values):
        """New values for some parameters (the others keep theirs): the problem's C++ parts are
        rebuilt on the same compiled library (no recompilation). ValueError for an unknown
        name or a bad value (nothing changes then)."""
        updated = dict(self._parameters)
        updated.update(values)
        parts = self.model.build(updated, self.horizon, **self._build_options)
        self._replace_model(parts["dynamics"], parts["stage_cost"], parts["terminal_cost"])
        _tron.Problem.clear_constraints(self)
        self._add_model_constraints(parts)
        for constraint, terminal, first in self._extra:
            if terminal:
                _tron.Problem.add_terminal_constraint(self, constraint)
            else:
                _tron.Problem.add_stage_constraint(self, constraint, first)
        self._parameters = updated

    def add_stage_constraint(self, constraint, first_step=0):
        _tron.Problem.add_stage_constraint(self, constraint, first_step)
        self._extra.append((constraint, False, first_step))

    def add_terminal_constraint(self, constraint):
        _tron.Problem.add_terminal_constraint(self, constraint)
        self._extra.append((constraint, True, 0))

    def clear_constraints(self):
        """Removes every side constraint, the model's included (for good: set_parameters does
        not bring them back)."""
        _tron.Problem.clear_constraints(self)
        self._extra = []
        self._model_constraints = False

    def __reduce__(self):
        bounds = self.control_bounds or (None, None)
        state = dict(horizon=self.horizon, x0=self.x0, parameters=self._parameters, u0=self.u0,
                     name=self.name, bounds=bounds, solver_options=dict(self.solver_options),
                     cache_dir=self._build_options["cache_dir"],
                     flags=self._build_options["flags"], extra_constraints=self._extra,
                     model_constraints=self._model_constraints)
        return _rebuild_problem, (self.model, state)

    def __repr__(self):
        return (f"<tron.symbolic.Problem '{self.name}' T={self.horizon} n={self.state_dim} "
                f"m={self.control_dim}>")

# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the tron authors
"""Keyword checks for the module's constructors and factories: an unknown keyword argument
raises TypeError naming it and the closest valid name (as tron.solve's options do) instead of
pybind11's list of every overload's signature."""
import functools
import re

from . import _tron


def keyword_names(function):
    """The parameter names of a pybind11 function or constructor, from its signature line."""
    doc = getattr(function, "__doc__", "") or ""
    match = re.search(r"\((.*?)\)\s*->", doc.splitlines()[0] if doc else "")
    if not match:
        return []
    names = re.findall(r"(?:^|,\s*)(\w+):", match.group(1))
    return [n for n in names if n != "self"]


def _checked(function, what, names):
    @functools.wraps(function)
    def call(*args, **kwargs):
        for key in kwargs:
            if key not in names:
                raise TypeError(_tron._unknown_keyword_message(what, key, names, "arguments"))
        return function(*args, **kwargs)
    return call


def check_keywords(namespace, classes, functions):
    """Wraps the __init__ of `classes` and the `functions` of `namespace` (a module dict)."""
    for name in classes:
        cls = namespace[name]
        names = keyword_names(cls.__init__)
        if names:
            cls.__init__ = _checked(cls.__init__, f"{name}()", names)
    for name in functions:
        names = keyword_names(namespace[name])
        if names:
            namespace[name] = _checked(namespace[name], f"{name}()", names)

# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the tron authors
"""Solves of problems without Python parts release the GIL: solves in parallel threads give the
serial results."""
import threading

import numpy as np

import tron
from conftest import double_integrator


def test_solves_in_parallel_threads_give_the_serial_results():
    A, B = double_integrator(30)
    problem = tron.LinearProblem(A, B, [1.0, -1.0, 0.5, 0.0], 30, Q=np.eye(4), R=0.1 * np.eye(2),
                                 l1_u=[0.2, 0.2])
    serial = tron.solve(problem).objective
    results = [None] * 4

    def work(k):
        results[k] = tron.solve(problem).objective

    threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert results == [serial] * 4

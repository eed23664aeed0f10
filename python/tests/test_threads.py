# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the tron authors
"""The GIL is released during C++ solves of problems without Python parts: another Python
thread keeps running while the solve is between two iteration callbacks."""
import threading

import numpy as np

import tron
from conftest import double_integrator


def test_other_threads_run_during_a_cpp_solve():
    A, B = double_integrator(60)
    problem = tron.LinearProblem(A, B, [1.0, -1.0, 0.5, 0.0], 60, Q=np.eye(4), R=0.1 * np.eye(2),
                                 l1_u=[0.2, 0.2], terminal={"Q": 10 * np.eye(4)})
    counter = [0]
    stop = threading.Event()

    def spin():
        while not stop.is_set():
            counter[0] += 1

    seen = []

    def callback(record):
        seen.append(counter[0])

    thread = threading.Thread(target=spin)
    thread.start()
    try:
        # eta decreasing slowly: many outer iterations, each a C++ inner solve without the GIL.
        result = tron.solve(problem, eta_initial=1.0, eta_decrease=0.7, eta_min=1e-6,
                            callback=callback)
    finally:
        stop.set()
        thread.join()
    assert result.usable
    # Between the first and the last callback the spinning thread made progress: the solve did
    # not hold the GIL (with it held, the counter could only move during the callbacks' own
    # Python bytecode, a handful of increments at most per switch interval).
    assert len(seen) >= 3
    assert seen[-1] > seen[0]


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

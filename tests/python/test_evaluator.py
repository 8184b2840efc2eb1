"""mixme.Evaluator: batched engine evaluation from numpy."""

import threading

import numpy as np
import pytest

import mixme


def test_evaluate_shapes_and_determinism():
    ev = mixme.Evaluator("hopper", partition="3x1", hidden=(16, 16), threads=2, episode_length=50)
    assert ev.n_genes == sum(ev.agent_sizes) and len(ev.agent_sizes) == 3
    genes = ev.initial_teams(6, seed=1)
    assert genes.dtype == np.float32 and genes.shape == (6, ev.n_genes)
    r = ev.evaluate(genes, seed=2, iteration=1)
    assert r.fitness.shape == (6,) and r.descriptors.shape == (6, 1)
    assert r.lengths.dtype == np.int32 and r.terms.shape == (6, len(r.term_names))
    assert r.env_steps == int(r.lengths.sum())
    assert set(r.reward_terms) == set(ev.term_names)
    one = mixme.Evaluator("hopper", partition="3x1", hidden=(16, 16), threads=1,
                          episode_length=50).evaluate(genes, seed=2, iteration=1)
    assert np.array_equal(one.fitness, r.fitness) and np.array_equal(one.descriptors, r.descriptors)
    # A sub-batch keyed by its first index gives the same numbers.
    tail = ev.evaluate(genes[4:], seed=2, iteration=1, first_index=4)
    assert np.array_equal(tail.fitness, r.fitness[4:])
    # Non-contiguous input works (copied once more).
    strided = ev.evaluate(np.asfortranarray(genes), seed=2, iteration=1)
    assert np.array_equal(strided.fitness, r.fitness)


def test_gil_released_while_evaluating():
    ev = mixme.Evaluator("hopper", hidden=(16, 16), threads=1, episode_length=300)
    genes = ev.initial_teams(40, seed=1)
    ticks = []
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks.append(1)
            done.wait(0.001)

    t = threading.Thread(target=count)
    t.start()
    ev.evaluate(genes)
    done.set()
    t.join()
    assert len(ticks) > 5  # the other Python thread ran during the evaluation


def test_errors():
    ev = mixme.Evaluator("hopper", hidden=(8,), threads=1, episode_length=10)
    with pytest.raises(TypeError, match="float32"):
        ev.evaluate(np.zeros((2, ev.n_genes)))
    with pytest.raises(TypeError, match="numpy float32 array"):
        ev.evaluate([[0.0] * ev.n_genes])
    with pytest.raises(ValueError, match=r"shape \(2, 3\) but must be \(n_teams, "):
        ev.evaluate(np.zeros((2, 3), dtype=np.float32))
    with pytest.raises(ValueError, match="shape"):
        ev.evaluate(np.zeros(ev.n_genes, dtype=np.float32))
    with pytest.raises(ValueError, match="unknown robot 'cat'"):
        mixme.Evaluator("cat")
    with pytest.raises(ValueError, match=r"threads must be an integer in \[0, "):
        mixme.Evaluator("hopper", threads=-1)
    with pytest.raises(ValueError, match=r"episode_length must be an integer in \[1, "):
        mixme.Evaluator("hopper", episode_length=0)


def test_threads_sharing_one_evaluator():
    """Python threads may share an Evaluator: batches are serialised, results unchanged."""
    ev = mixme.Evaluator("hopper", hidden=(8,), threads=2, episode_length=30)
    genes = ev.initial_teams(8, seed=4)
    expected = ev.evaluate(genes, seed=1, iteration=2).fitness
    results = [None] * 4

    def work(i):
        results[i] = ev.evaluate(genes, seed=1, iteration=2).fitness

    threads = [threading.Thread(target=work, args=(i,)) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert all(np.array_equal(r, expected) for r in results)


def _sigint_after(seconds):
    import os
    import signal
    timer = threading.Timer(seconds, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    return timer


def test_ctrl_c_stops_a_long_evaluate_at_the_next_episode():
    """SIGINT during a long evaluate: KeyboardInterrupt as soon as the running episodes end,
    not after the batch; the evaluator then gives the uninterrupted numbers bit for bit."""
    import signal
    import time
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    # HalfCheetah never terminates early: every episode runs its 1000 steps.
    kw = dict(hidden=(16, 16), threads=2, episode_length=1000)
    ev = mixme.Evaluator("halfcheetah", **kw)
    genes = ev.initial_teams(2000, seed=1)
    start = time.monotonic()
    ev.evaluate(genes[:4], seed=1)
    episode = (time.monotonic() - start) / 2  # 4 episodes on 2 threads
    batch = episode * len(genes) / 2
    timer = _sigint_after(0.5)
    start = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        ev.evaluate(genes, seed=1)
    elapsed = time.monotonic() - start
    timer.join()
    # The episodes running when the signal came, with a margin for load noise (the whole
    # batch takes minutes).
    assert elapsed < 0.5 + 8 * episode + 5.0, (elapsed, episode, batch)
    assert elapsed < batch / 4, (elapsed, batch)
    # Not corrupted: the same evaluator equals a fresh one on a small batch.
    fresh = mixme.Evaluator("halfcheetah", **kw).evaluate(genes[:6], seed=3, iteration=2)
    again = ev.evaluate(genes[:6], seed=3, iteration=2)
    assert np.array_equal(again.fitness, fresh.fitness)
    assert np.array_equal(again.descriptors, fresh.descriptors)


def test_ctrl_c_stops_map_elites_evaluate():
    import time
    algo = mixme.MapElites({"env": "halfcheetah", "batch_size": 2000, "episode_length": 1000,
                            "policy": {"hidden": [16, 16]}, "threads": 2,
                            "archive": {"cells": 16, "cvt_samples": 1000}})
    genes = algo.ask()
    timer = _sigint_after(0.5)
    start = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        algo.evaluate(genes)
    timer.join()
    assert time.monotonic() - start < 15
    assert algo._core.pending  # still waiting for its tell

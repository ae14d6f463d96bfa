"""Stability maps run in contiguous value blocks on a pool (issue 14)."""

from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor

import numpy as np
import pytest

from gyrorotor import ASYMMETRIC
from gyrorotor.analysis import stability
from gyrorotor.analysis.stability import CHUNKS_PER_WORKER, stability_map, value_blocks

VALUES = np.linspace(1.2, 2.4, 7)
SPEEDS = [0.0, 2.0, 4.0]


@pytest.mark.parametrize("size", [1, 2, 5, 6, 7, 13, 40])
@pytest.mark.parametrize("workers", [1, 2, 3])
def test_blocks_are_contiguous_and_balanced(size, workers):
    values = np.linspace(0.0, 1.0, size)
    blocks = value_blocks(values, workers)
    assert len(blocks) == min(size, CHUNKS_PER_WORKER * workers)
    assert np.array_equal(np.concatenate([np.array(b) for b in blocks]), values)
    sizes = [len(b) for b in blocks]
    assert min(sizes) >= 1 and max(sizes) - min(sizes) <= 1


def test_worker_count_of_executors():
    with ThreadPoolExecutor(3) as ex:
        assert stability._workers(ex) == 3

    class Bare:  # an executor without _max_workers (e.g. dask's ClientExecutor)
        pass

    assert stability._workers(Bare()) >= 1


def _same(a, b):
    assert len(a.results) == len(b.results)
    for x, y in zip(a.results, b.results, strict=True):
        assert x.regions == y.regions
        assert np.array_equal(x.critical_speeds, y.critical_speeds)
        assert x.solves == y.solves and x.error_estimate == y.error_estimate


@pytest.fixture(scope="module")
def serial():
    return stability_map(ASYMMETRIC, "alpha", VALUES, SPEEDS, n=6, tol=None)


def test_chunked_process_pool_is_bitwise_serial(serial):
    submitted = []
    with ProcessPoolExecutor(2) as ex:
        real = ex.submit

        def spy(fn, *args):
            submitted.append(args[2])
            return real(fn, *args)

        ex.submit = spy
        pooled = stability_map(ASYMMETRIC, "alpha", VALUES, SPEEDS, n=6, tol=None, executor=ex)
    assert len(submitted) == min(VALUES.size, 2 * CHUNKS_PER_WORKER)  # blocks, not values
    assert [v for block in submitted for v in block] == [float(v) for v in VALUES]
    _same(serial, pooled)


def test_chunked_thread_pool_is_bitwise_serial(serial):
    with ThreadPoolExecutor(2) as ex:
        _same(serial, stability_map(ASYMMETRIC, "alpha", VALUES, SPEEDS, n=6, tol=None,
                                    executor=ex))

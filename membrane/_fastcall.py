"""Low-overhead numeric calls of casadi Functions (private).

``Function.__call__`` converts every argument to a ``DM`` and every result
back: about 20-80 microseconds per call, whatever the size of the Function.
Scalar loops (Brent, Newton, continuation, shooting) make thousands of calls,
so that overhead dominated them.  :class:`FastCall` evaluates through casadi's
buffer interface (``Function.buffer``) on preallocated numpy arrays: under a
microsecond of overhead per call.  Results are dense numpy arrays in casadi's
column-major layout, reshaped to the output's shape.
"""

from __future__ import annotations

import threading
from typing import Any

import casadi as ca
import numpy as np

__all__ = ["FastCall", "NumpySX", "fast", "numpy_sx"]


class FastCall:
    """Numeric evaluator of a casadi Function on dense float inputs (not thread-safe).

    Parameters
    ----------
    function : casadi.Function
        Any Function with dense inputs.

    Examples
    --------
    >>> import casadi as ca
    >>> x = ca.SX.sym("x", 2)
    >>> f = FastCall(ca.Function("f", [x], [ca.sumsqr(x), ca.jacobian(ca.sumsqr(x), x)]))
    >>> v, j = f([1.0, 2.0])
    >>> float(v[0, 0]), j.tolist()
    (5.0, [[2.0, 4.0]])
    """

    def __init__(self, function: ca.Function) -> None:
        if not isinstance(function, ca.Function):
            raise TypeError(f"FastCall: function must be a casadi.Function, got {function!r}")
        self.function = function
        self._args = []
        for i in range(function.n_in()):
            sp = function.sparsity_in(i)
            if not sp.is_dense():
                raise ValueError(f"FastCall: input {i} of {function.name()} is not dense")
            self._args.append(np.zeros(sp.nnz()))
        self._res, self._out = [], []
        for i in range(function.n_out()):
            sp = function.sparsity_out(i)
            nz = np.zeros(sp.nnz())
            self._res.append(nz)
            index = None if sp.is_dense() else np.asarray(sp.find(), dtype=int)
            self._out.append((sp.size1(), sp.size2(), index))
        self._buffer, self._trigger = function.buffer()
        for i, a in enumerate(self._args):
            self._buffer.set_arg(i, memoryview(a))
        for i, r in enumerate(self._res):
            self._buffer.set_res(i, memoryview(r))

    def __call__(self, *args: Any) -> list[np.ndarray]:
        """Evaluate; each argument is a float or an array of the input's size (column-major)."""
        for buf, value in zip(self._args, args, strict=True):
            try:
                buf[:] = value
            except ValueError:
                buf[:] = np.ravel(value, order="F")
        self._trigger()
        out = []
        for nz, (rows, cols, index) in zip(self._res, self._out, strict=True):
            if index is None:
                dense = nz.copy()
            else:
                dense = np.zeros(rows * cols)
                dense[index] = nz
            out.append(dense.reshape(cols, rows).T if cols > 1 else dense.reshape(rows, 1))
        return out

    def set_input(self, index: int, value: Any) -> None:
        """Store the value of input ``index`` (kept by :meth:`dense_vector_call`)."""
        self._args[index][:] = np.ravel(value, order="F")

    def dense_vector_call(self, y: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
        """For ``F(x, p, ...) -> (r, J)`` with dense outputs: evaluate at ``x = y[:-1], p = y[-1]``.

        Further inputs keep the values last stored (:meth:`set_input`).  Returns
        ``(r, J)`` as fresh arrays (``J`` of shape (n, n + 1)), or None when an output
        is sparse (then use ``__call__``).
        """
        if len(self._args) < 2 or any(index is not None for _, _, index in self._out):
            return None
        self._args[0][:] = y[:-1]
        self._args[1][0] = y[-1]
        self._trigger()
        rows, cols, _ = self._out[1]
        return self._res[0].copy(), self._res[1].reshape(cols, rows).T.copy()

    def scalars(self, *args: float) -> list[float]:
        """Evaluate a Function with scalar outputs; returns them as floats."""
        for buf, value in zip(self._args, args, strict=True):
            buf[0] = value
        self._trigger()
        return [float(r[0]) if r.size else 0.0 for r in self._res]


_LOCAL = threading.local()


def fast(function: ca.Function) -> FastCall:
    """The :class:`FastCall` of ``function`` for this thread (cached; buffers are per thread).

    Examples
    --------
    >>> import casadi as ca
    >>> x = ca.SX.sym("x")
    >>> f = ca.Function("f", [x], [2 * x])
    >>> fast(f) is fast(f), fast(f).scalars(1.5)
    (True, [3.0])
    """
    cache = getattr(_LOCAL, "cache", None)
    if cache is None:
        cache = _LOCAL.cache = {}
    entry = cache.get(id(function))
    if entry is None or entry[0] is not function:
        if len(cache) > 512:
            cache.clear()
        entry = cache[id(function)] = (function, FastCall(function))
    return entry[1]


def _numpy_ops() -> dict[int, Any]:
    ops = {
        "ADD": np.add, "SUB": np.subtract, "MUL": np.multiply, "DIV": np.divide,
        "NEG": np.negative, "SQ": np.square, "TWICE": lambda a: a + a, "INV": np.reciprocal,
        "EXP": np.exp, "LOG": np.log, "SQRT": np.sqrt, "POW": np.power, "CONSTPOW": np.power,
        "SIN": np.sin, "COS": np.cos, "TAN": np.tan, "TANH": np.tanh, "SINH": np.sinh,
        "COSH": np.cosh, "FABS": np.abs, "FMIN": np.minimum, "FMAX": np.maximum,
        "SIGN": np.sign, "ATAN": np.arctan, "ATAN2": np.arctan2, "ASIN": np.arcsin,
        "ACOS": np.arccos, "LOG1P": np.log1p, "EXPM1": np.expm1, "COPYSIGN": np.copysign,
        "ASSIGN": lambda a: a,
    }
    return {getattr(ca, f"OP_{k}"): v for k, v in ops.items() if hasattr(ca, f"OP_{k}")}


class NumpySX:
    """Vectorised numpy evaluation of a scalar-input, scalar-output SX Function's algorithm.

    Each instruction of the SX algorithm becomes one numpy operation on whole
    arrays, so a grid of n points costs one pass over the instructions instead of
    n passes of casadi's virtual machine (``Function.map``).  Built only for SX
    Functions whose operations all have a numpy equivalent (:func:`numpy_sx`
    returns None otherwise).

    Parameters
    ----------
    function : casadi.Function
        An SX Function with scalar inputs and outputs.

    Examples
    --------
    >>> import casadi as ca, numpy as np
    >>> x, c = ca.SX.sym("x"), ca.SX.sym("c")
    >>> f = NumpySX(ca.Function("f", [x, c], [ca.sin(x) * c + x**2]))
    >>> f(np.array([0.0, 1.0]), 2.0)[0].round(6).tolist()
    [0.0, 2.682942]
    """

    def __init__(self, function: ca.Function) -> None:
        if not function.is_a("SXFunction"):
            raise TypeError(f"NumpySX: {function.name()} is not an SX Function")
        if any(function.numel_in(i) != 1 for i in range(function.n_in())) or any(
                function.numel_out(i) != 1 for i in range(function.n_out())):
            raise ValueError(f"NumpySX: {function.name()} has non-scalar inputs or outputs")
        ops = _numpy_ops()
        program = []
        for k in range(function.n_instructions()):
            op = function.instruction_id(k)
            ins, outs = function.instruction_input(k), function.instruction_output(k)
            if op == ca.OP_INPUT:
                program.append(("in", outs[0], ins[0]))
            elif op == ca.OP_OUTPUT:
                program.append(("out", outs[0], ins[0]))
            elif op == ca.OP_CONST:
                program.append(("const", outs[0], function.instruction_constant(k)))
            elif op in ops:
                program.append((ops[op], outs[0], tuple(ins)))
            else:
                raise ValueError(f"NumpySX: operation {op} of {function.name()} has no numpy "
                                 "equivalent")
        self.function = function
        self._program = program
        self._n_work = function.sz_w()
        self._n_out = function.n_out()

    def __call__(self, *args: Any) -> list[np.ndarray]:
        """Evaluate on broadcastable arrays; returns one array per output."""
        arrays = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in args))
        shape = arrays[0].shape
        work: list[Any] = [None] * self._n_work
        out: list[Any] = [None] * self._n_out
        with np.errstate(all="ignore"):
            for op, dest, src in self._program:
                if op == "in":
                    work[dest] = arrays[src]
                elif op == "const":
                    work[dest] = src
                elif op == "out":
                    out[dest] = np.broadcast_to(work[src], shape).astype(float)
                else:
                    work[dest] = op(*(work[i] for i in src[: _arity(op)]))
        return out


def _arity(op: Any) -> int:
    nin = getattr(op, "nin", None)
    return nin if isinstance(nin, int) else 1


def numpy_sx(function: ca.Function) -> NumpySX | None:
    """A :class:`NumpySX` of ``function``, or None if its algorithm cannot be vectorised.

    Examples
    --------
    >>> import casadi as ca
    >>> x = ca.SX.sym("x")
    >>> numpy_sx(ca.Function("f", [x], [ca.erf(x)])) is None
    True
    """
    try:
        return NumpySX(function)
    except (TypeError, ValueError):
        return None

"""Exact ranks of many integer matrices at once: elimination modulo primes in numpy.

The rank of an integer matrix modulo a prime ``p`` is at most its rank over
Q, and equal unless ``p`` divides every nonzero maximal minor.  A nonzero
minor is at most Hadamard's bound ``H`` in absolute value, so it cannot be
divisible by distinct primes whose product exceeds ``H``: the largest of the
ranks modulo such a set of primes *is* the rank over Q.  :func:`batch_rank`
takes as many fixed 31-bit primes as the bound of the batch asks for (two
for the joint-vector matrices of the synthesiser), eliminates all matrices
of the batch together in ``int64`` (residues below 2³¹, so every product
fits), and gives each matrix its certified rank.  No float is involved.

Examples
--------
>>> batch_rank([[(1, 2, 3), (2, 4, 6)], [(1, 0, 0), (0, 1, 0)], [(0, 0, 0), (0, 0, 0)]])
(1, 2, 0)
>>> p = PRIMES[0]
>>> batch_rank([[(p, 0), (0, 1)]])     # rank 1 modulo the first prime, 2 over Q
(2,)
"""

from __future__ import annotations

from math import isqrt, prod

import numpy as np

__all__ = ["PRIMES", "batch_rank", "primes_for_bound"]

#: the largest primes below 2³¹, in decreasing order
PRIMES = (2147483647, 2147483629, 2147483587, 2147483579, 2147483563, 2147483549,
          2147483543, 2147483497, 2147483489, 2147483477, 2147483423, 2147483399)

#: entries are accepted up to this size (larger batches go through Python ints)
_ENTRY_LIMIT = 2**62


def primes_for_bound(bound: int) -> tuple[int, ...]:
    """The fewest leading :data:`PRIMES` whose product exceeds ``bound``.

    >>> len(primes_for_bound(10**12)), len(primes_for_bound(2**70))
    (2, 3)
    """
    chosen = []
    for p in PRIMES:
        chosen.append(p)
        if prod(chosen) > bound:
            return tuple(chosen)
    raise ValueError(f"bound {bound} needs more than {len(PRIMES)} primes")


def _hadamard_bound(largest: int, rows: int, cols: int) -> int:
    """An integer ≥ every minor of a ``rows × cols`` matrix with entries ≤ ``largest``.

    A k×k minor is at most ``∏ |row| ≤ (√k · largest)^k`` (Hadamard); taken at
    ``k = min(rows, cols)`` with ``√k`` rounded up this bounds every size.
    """
    k = min(rows, cols)
    root = isqrt(k)
    if root * root < k:
        root += 1
    return max(1, root * largest) ** k


def _inverse(values: np.ndarray, p: int) -> np.ndarray:
    """``values⁻¹ mod p`` (Fermat), element by element; ``values`` nonzero below ``p``."""
    result = np.ones_like(values)
    base = values.copy()
    exponent = p - 2
    while exponent:
        if exponent & 1:
            result = result * base % p
        base = base * base % p
        exponent >>= 1
    return result


def _ranks_mod(matrices: np.ndarray, p: int) -> np.ndarray:
    """The rank modulo ``p`` of every matrix of the ``(B, m, n)`` batch of residues."""
    a = matrices.copy()
    count, m, n = a.shape
    rank = np.zeros(count, dtype=np.int64)
    rows = np.arange(m)
    for c in range(n):
        candidates = (a[:, :, c] != 0) & (rows[None, :] >= rank[:, None])
        has = candidates.any(axis=1)
        if not has.any():
            continue
        chosen = np.flatnonzero(has)
        target = rank[chosen]
        source = candidates[chosen].argmax(axis=1)
        swapped = a[chosen, source].copy()
        a[chosen, source] = a[chosen, target]
        pivot_rows = swapped * _inverse(swapped[:, c], p)[:, None] % p
        a[chosen, target] = pivot_rows
        factors = a[chosen, :, c].copy()
        factors[rows[None, :] <= target[:, None]] = 0
        a[chosen] = (a[chosen] - factors[:, :, None] * pivot_rows[:, None, :]) % p
        rank[chosen] += 1
    return rank


def _integer_array(matrices) -> np.ndarray:
    """``matrices`` as an ``int64`` array; anything but integers is refused."""
    array = np.asarray(matrices)
    if array.size == 0:
        return array.astype(np.int64)
    if array.dtype.kind not in "iu" and (
            array.dtype != object or not all(type(x) is int for x in array.flat)):
        raise ValueError(f"batch_rank takes integer matrices, not {array.dtype} entries")
    if max(int(array.max()), -int(array.min())) > _ENTRY_LIMIT:
        raise ValueError("entries beyond ±2**62 are not accepted by batch_rank")
    return array.astype(np.int64)


def batch_rank(matrices) -> tuple[int, ...]:
    """The exact rank over Q of every integer matrix of a batch of one shape.

    ``matrices`` is a sequence of ``m × n`` integer matrices (nested
    sequences of ints, or an integer array of shape ``(B, m, n)``).  Each rank
    is the largest of its ranks modulo :func:`primes_for_bound` of the batch's
    Hadamard bound, which is the rank over Q (see the module notes); a prime
    after the first is tried only on the matrices still below full rank.
    Entries beyond ±2⁶² are refused (use :func:`gapoc.integer_linalg.rank`).

    >>> batch_rank(np.zeros((0, 3, 4), dtype=np.int64))
    ()
    >>> batch_rank([[(2**40, 1), (2**40 + 2, 1)], [(3, 6), (1, 2)]])
    (2, 1)
    """
    array = _integer_array(matrices)
    if array.ndim == 1 and array.size == 0:
        return ()
    if array.ndim != 3:
        raise ValueError(f"matrices must have shape (count, rows, cols), not {array.shape}")
    count, m, n = array.shape
    if count == 0 or m == 0 or n == 0:
        return (0,) * count
    largest = max(int(array.max()), -int(array.min()))
    full = min(m, n)
    best = np.zeros(count, dtype=np.int64)
    open_ = np.arange(count)
    for p in primes_for_bound(_hadamard_bound(largest, m, n)):
        ranks = _ranks_mod(array[open_] % p, p)
        best[open_] = np.maximum(best[open_], ranks)
        open_ = open_[best[open_] < full]
        if open_.size == 0:
            break
    return tuple(int(r) for r in best)

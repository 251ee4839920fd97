"""numpy's SeedSequence state words, compiled (numba), for the per-trial Generators."""

from __future__ import annotations

import numpy as np
from numba import njit

_M32 = np.uint64(0xFFFFFFFF)
_S16 = np.uint64(16)
# numpy's SeedSequence constants (numpy/random/bit_generator.pyx, after O'Neill's seed_seq)
_INIT_A = np.uint64(0x43B0D7E5)
_MULT_A = np.uint64(0x931E8875)
_INIT_B = np.uint64(0x8B51F9DD)
_MULT_B = np.uint64(0x58F38DED)
_MIX_L = np.uint64(0xCA01F9DD)
_MIX_R = np.uint64(0x4973F715)


@njit(cache=True)
def _seed_state(entropy, n_words):
    """Return numpy's ``SeedSequence(...).generate_state(n_words, uint32)`` from its entropy.

    ``entropy`` holds the assembled words (the run's, padded, then the spawn key's); the pool
    of 4 words is mixed from them. 32-bit arithmetic in uint64 lanes, masked.
    """
    h = _INIT_A
    pool = np.zeros(4, np.uint64)
    n = len(entropy)
    for i in range(4):
        v = entropy[i] if i < n else np.uint64(0)
        v = (v ^ h) & _M32
        h = (h * _MULT_A) & _M32
        v = (v * h) & _M32
        pool[i] = v ^ (v >> _S16)
    for src in range(4 + max(n - 4, 0)):
        for dst in range(4):
            if src < 4:
                if src == dst:
                    continue
                v = pool[src]
            else:
                v = entropy[src]
            v = (v ^ h) & _M32
            h = (h * _MULT_A) & _M32
            v = (v * h) & _M32
            v ^= v >> _S16
            r = (_MIX_L * pool[dst] - _MIX_R * v) & _M32
            pool[dst] = r ^ (r >> _S16)
    out = np.empty(n_words, np.uint32)
    h = _INIT_B
    for i in range(n_words):
        v = (pool[i % 4] ^ h) & _M32
        h = (h * _MULT_B) & _M32
        v = (v * h) & _M32
        out[i] = v ^ (v >> _S16)
    return out

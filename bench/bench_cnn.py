#!/usr/bin/env python3
"""The convolutional policy's forward pass on one observation, by implementation, and
OpenAI-ES's own share of a Breakout generation.

- torch with one thread (the implementation the policy uses: 1/255 and the virtual batch
  normalisation folded into the weights, so a step is a plain forward pass), for the
  nature and a3c networks;
- numpy with its BLAS (im2col and matrix products), the same nature network, for
  comparison;
- one generation of ``ini/study/breakout_es.ini`` (population 40, 1.7 M parameters, the
  noise table): the share of its time spent outside the episodes (asking, the gradient,
  Adam, bookkeeping), from es.py's closing line.

    python bench/bench_cnn.py [REPEATS]      (default 300)
"""

import os
import re
import subprocess
import sys
import tempfile
import time

# One thread for numpy's BLAS too, as in every process the project starts: a fair match.
for _name in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_name, "1")

import numpy as np  # noqa: E402

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from bench_core import machine_line  # noqa: E402

from evorobotpy2.config import load_config  # noqa: E402
from evorobotpy2.policies import make_policy  # noqa: E402


def per_call(fn, repeats):
    for _ in range(10):
        fn()
    t = time.perf_counter()
    for _ in range(repeats):
        fn()
    return (time.perf_counter() - t) / repeats * 1000


def numpy_forward(policy):
    """The same network in numpy (im2col + BLAS), from the policy's fused weights."""
    layers = [(w.numpy(), b.numpy(), kind, stride) for w, b, kind, stride in policy._fused]

    def conv(x, w, b, stride):
        c, h, width = x.shape
        out, _, k, _ = w.shape
        oh, ow = (h - k) // stride + 1, (width - k) // stride + 1
        s = x.strides
        cols = np.lib.stride_tricks.as_strided(
            x, (oh, ow, c, k, k), (s[1] * stride, s[2] * stride, s[0], s[1], s[2])
        ).reshape(oh * ow, c * k * k)
        return (cols @ w.reshape(out, -1).T + b).T.reshape(out, oh, ow)

    def forward(obs):
        x = obs.astype(np.float32)
        for w, b, kind, stride in layers[:-1]:
            x = np.maximum(conv(x, w, b, stride) if kind == "conv" else w @ x.ravel() + b, 0)
        w, b, _, _ = layers[-1]
        return w @ x.ravel() + b

    return forward


def main():
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 300
    print(machine_line())
    ini = os.path.join(HERE, "ini", "study", "breakout_es.ini")
    results = {}
    for network in ("nature", "a3c"):
        config = load_config(ini, {"network": network, "vbn": "32"})
        policy = make_policy(config)
        policy.init_genotype(1)
        obs, _ = policy.env.reset(seed=1)
        policy.forward(obs)
        results[network] = per_call(lambda p=policy, o=obs: p.forward(o), repeats)
        if network == "nature":
            forward = numpy_forward(policy)
            np.testing.assert_allclose(forward(obs), policy.forward(obs), rtol=1e-3, atol=1e-4)
            results["numpy"] = per_call(lambda f=forward, o=obs: f(o), repeats)
        policy.close()
    print(
        f"forward pass of one observation, nature network, torch (1 thread): "
        f"{results['nature']:.3f} ms  (target <= 1 ms)"
    )
    print(
        f"                               nature network, numpy + BLAS:      "
        f"{results['numpy']:.3f} ms  ({results['numpy'] / results['nature']:.1f}x torch)"
    )
    print(
        f"                               a3c network, torch (1 thread):     {results['a3c']:.3f} ms"
    )
    with tempfile.TemporaryDirectory() as tmp:
        short = os.path.join(tmp, "breakout.ini")
        with open(short, "w") as fh:
            fh.write(load_config(ini, {"maxmsteps": "0.001"}).ini_text())
        t = time.perf_counter()
        proc = subprocess.run(
            [sys.executable, os.path.join(HERE, "bin", "es.py"), "-f", short, "-o", tmp],
            capture_output=True,
            text=True,
            check=True,
        )
        seconds = time.perf_counter() - t
    m = re.search(r"Simulation time: \S+, (\d+) steps/s, ([\d.]+)% of generation", proc.stdout)
    print(
        f"one Breakout generation (population 40, 1,686,180 parameters): {seconds:.0f} s, "
        f"{m.group(1)} steps/s; OpenAI-ES's own work {m.group(2)}% of it (target < 5%)"
    )


if __name__ == "__main__":
    main()

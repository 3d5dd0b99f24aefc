#!/usr/bin/env python3
"""torch's three CPU Adam implementations on the minibatch steps of the study's Slime
Volley PPO (a 12-256-256-6 tanh network, minibatches of 32, weight decay 1e-4, Adam's
eps 1e-5, one torch thread), side by side in one run: the for-loop Adam, the multi-tensor
(``foreach``) Adam that ``[ALGO] speedups = 1`` selects, and the ``fused`` one. Printed:
seconds per ``--steps`` minibatch steps (forward, backward and the optimiser's step; the
best of ``--rounds``, the three alternating), each over the multi-tensor Adam's, and the
largest difference of their parameters from the multi-tensor Adam's after those steps
(0: the same numbers bit for bit). ``--whole STEPS`` then trains the study's
``slimevolley_ppo_zoo.ini`` for STEPS steps with ``[ALGO] fused_adam`` 0 and 1, alternating,
``--rounds`` times each (each its own ``es.py`` process): the whole run's steps per second.

    python bench/bench_adam.py [--steps 300] [--rounds 3] [--whole 40960]
"""

import argparse
import os
import statistics
import sys
import tempfile
import time

import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from bench_core import machine_line  # noqa: E402

VARIANTS = {
    "for-loop": {"foreach": False},
    "multi-tensor": {"foreach": True},
    "fused": {"fused": True},
}


def train(steps: int, options: dict) -> tuple[torch.Tensor, float]:
    """The network's parameters after ``steps`` minibatch steps, and the seconds taken."""
    torch.manual_seed(0)
    net = torch.nn.Sequential(
        torch.nn.Linear(12, 256),
        torch.nn.Tanh(),
        torch.nn.Linear(256, 256),
        torch.nn.Tanh(),
        torch.nn.Linear(256, 6),
    )
    optimiser = torch.optim.Adam(
        net.parameters(), lr=2.5e-4, eps=1e-5, weight_decay=1e-4, **options
    )
    data = torch.Generator().manual_seed(1)
    start = time.perf_counter()
    for _ in range(steps):
        loss = (net(torch.randn(32, 12, generator=data)) ** 2).mean()
        optimiser.zero_grad()
        loss.backward()
        optimiser.step()
    seconds = time.perf_counter() - start
    return torch.cat([p.detach().flatten() for p in net.parameters()]), seconds


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--steps", type=int, default=300)
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("--whole", type=int, default=0, metavar="STEPS", help="also whole runs")
    args = p.parse_args()
    torch.set_num_threads(1)
    print(machine_line())
    best = {name: float("inf") for name in VARIANTS}
    params = {}
    for _ in range(args.rounds):
        for name, options in VARIANTS.items():
            params[name], seconds = train(args.steps, options)
            best[name] = min(best[name], seconds)
    ref = "multi-tensor"
    print(f"{args.steps} minibatch steps, best of {args.rounds}:")
    for name in VARIANTS:
        diff = (params[name] - params[ref]).abs().max().item()
        print(
            f"  {name:13s} {best[name]:.3f} s  x{best[name] / best[ref]:.2f} of {ref}  "
            f"largest parameter difference {diff:.2g}"
        )
    if args.whole:
        whole_runs(args.whole, args.rounds)


def whole_runs(steps: int, rounds: int) -> None:
    from bench_ppo_envs import train as train_ini

    rates: dict[str, list[float]] = {"0": [], "1": []}
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(rounds):
            for fused in rates:
                done, wall, cpu = train_ini(
                    "slimevolley_ppo_zoo.ini", steps, tmp, f"r{r}f{fused}", {"fused_adam": fused}
                )
                rates[fused].append(done / cpu)
                print(f"  fused_adam = {fused}, round {r + 1}: {done / cpu:.0f} steps per CPU s")
    base = statistics.median(rates["0"])
    for fused, values in rates.items():
        rate = statistics.median(values)
        print(
            f"slimevolley_ppo_zoo fused_adam = {fused}: {rate:.0f} steps per CPU second, "
            f"x{rate / base:.2f}"
        )


if __name__ == "__main__":
    main()

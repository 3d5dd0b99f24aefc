"""How flat OpenAI-ES's fitness landscape is on Slime Volley: per generation, the share of
mirrored pairs whose two members tie, the share of the population at the generation's
lowest score, and whether any pair is informative at all; and the network's output scale.

    python bench/slime_landscape.py INI [SEED] [GENERATIONS]

e.g. ``ini/study/slimevolley_symmetric_supersymmetric_es.ini 1 30`` (docs/reproduce.md,
figures 5 and 6). It trains for real (GENERATIONS generations) and reports as it goes.
"""

import os
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from evorobotpy2.config import load_config  # noqa: E402
from evorobotpy2.evaluation import FixedGenotypes, SerialEvaluator  # noqa: E402
from evorobotpy2.evolution import EvolutionRun  # noqa: E402
from evorobotpy2.policies import make_policy  # noqa: E402


class Recording(SerialEvaluator):
    """The serial evaluator, keeping every generation's fitnesses."""

    def __init__(self, policy):
        super().__init__(policy)
        self.fitness = []

    def evaluate(self, batches, normalization):
        results = super().evaluate(batches, normalization)
        for batch, got in zip(batches, results, strict=True):
            if not isinstance(batch.candidates, FixedGenotypes):  # not a post-evaluation
                self.fitness.append(np.array([r.fitness for r in got]))
        return results


def output_scale(policy, seed):
    policy.set_genotype(policy.init_genotype(seed))
    obs, _ = policy.env.reset(seed=seed)
    outs = []
    for _ in range(300):
        out = policy.net.activate(obs)
        outs.append(np.abs(out))
        obs, _, term, trunc, _ = policy.env.step(out)
        if term or trunc:
            break
    return float(np.mean(outs))


def main():
    ini = sys.argv[1]
    seed = int(sys.argv[2]) if len(sys.argv) > 2 else 1
    generations = int(sys.argv[3]) if len(sys.argv) > 3 else 30
    config = load_config(ini)
    policy = make_policy(config)
    print(f"initial network: mean |output| {output_scale(policy, seed):.4f}")
    evaluator = Recording(policy)
    with tempfile.TemporaryDirectory() as tmp:
        run = EvolutionRun(config, seed, tmp, evaluator=evaluator, policy=policy)
        rows = []
        for g in range(generations):
            run.generation()
            f = evaluator.fitness[-1]
            tied = float(np.mean(f[0::2] == f[1::2]))
            at_min = float(np.mean(f == f.min()))
            rows.append((tied, at_min))
            print(
                f"gen {g}: tied pairs {tied:.2f}, at the lowest score {at_min:.2f}, "
                f"best {f.max():.1f}, mean {f.mean():.2f}",
                flush=True,
            )
    tied = np.array([r[0] for r in rows])
    print(
        f"{ini}: tied pairs {tied.mean():.3f}, generations without an informative pair "
        f"{np.mean(tied == 1.0):.2f}, population at the lowest score "
        f"{np.mean([r[1] for r in rows]):.3f}"
    )


if __name__ == "__main__":
    main()

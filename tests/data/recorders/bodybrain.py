"""Record evorobotpy2's envBodybrainCustom (tests/data/evorobotpy2_bodybrain.npz).

    python tests/data/recorders/bodybrain.py PATH/TO/evorobotpy2/bin/envBodybrainCustom.py

evorobotpy2's file is loaded as it is, with a stand-in for the few parts of the old ``gym``
it imports (its ``Env`` base class, ``spaces.Box``, ``utils.seeding``): it ran on gym <= 0.21,
which no longer installs. Two things are set from outside, as xenvs' environment does them:
the terrain generator is ``numpy.random.default_rng(seed)`` (gymnasium's ``reset(seed=)``;
evorobotpy2's gym gave a RandomState, whose ``randint`` is ``integers`` here), and each
episode starts in a new Box2D world (evorobotpy2 reused one across resets). Each episode:
body parameters drawn at random, the reset, then random actions (some outside [-1, 1]).
"""

import importlib.util
import sys
import types

import numpy as np


def stand_in_gym() -> None:
    gym = types.ModuleType("gym")
    gym.Env = object
    spaces = types.ModuleType("gym.spaces")
    spaces.Box = lambda low, high: (np.asarray(low), np.asarray(high))
    utils = types.ModuleType("gym.utils")
    utils.colorize = lambda text, *a, **k: text
    seeding = types.ModuleType("gym.utils.seeding")
    seeding.np_random = lambda seed=None: (Terrain(np.random.default_rng(seed)), seed)
    utils.seeding = seeding
    gym.spaces, gym.utils = spaces, utils
    sys.modules.update(
        {"gym": gym, "gym.spaces": spaces, "gym.utils": utils, "gym.utils.seeding": seeding}
    )


class Terrain:
    """RandomState's calls the environment makes, on a numpy Generator."""

    def __init__(self, rng):
        self.rng = rng

    def uniform(self, low, high):
        return self.rng.uniform(low, high)

    def randint(self, low, high):
        return int(self.rng.integers(int(low), int(high)))

    def rand(self):
        return self.rng.random()


def main(path: str, out: str = "tests/data/evorobotpy2_bodybrain.npz") -> None:
    stand_in_gym()
    import Box2D

    spec = importlib.util.spec_from_file_location("envBodybrainCustom", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    env = module.customEnv()
    record = {}
    rng = np.random.default_rng(12345)
    for ep, scale in enumerate((0.0, 0.6, 1.5)):
        params = rng.normal(size=env.getNumParams()) * scale
        actions = rng.uniform(-1.3, 1.3, size=(300, env.njoints))
        env.setParams(params)
        env.np_random = Terrain(np.random.default_rng(ep))
        env.world, env.terrain = Box2D.b2World(), None  # a new world, as xenvs' resets
        first = env.reset()
        obs, rewards, done = [], [], []
        for a in actions:
            o, r, d, _ = env.step(a)
            obs.append(o)
            rewards.append(r)
            done.append(d)
            if d:
                break
        record.update(
            {
                f"ep{ep}_seed": ep,
                f"ep{ep}_params": params,
                f"ep{ep}_actions": actions[: len(obs)],
                f"ep{ep}_reset_obs": first,
                f"ep{ep}_obs": np.array(obs),
                f"ep{ep}_rewards": np.array(rewards),
                f"ep{ep}_done": np.array(done),
            }
        )
    np.savez_compressed(out, **record)
    print(out, {k: v.shape for k, v in record.items() if k.endswith("_obs")})


if __name__ == "__main__":
    main(*sys.argv[1:])

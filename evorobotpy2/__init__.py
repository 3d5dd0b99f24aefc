"""evorobotpy2: evolutionary robotics from ini files, compatible with Stefano Nolfi's
evorobotpy2, with the variants of Milano & Nolfi's study (super-symmetric OpenAI-ES, action
noise policy modes).

The Python API (:mod:`evorobotpy2.api`): ``load_config``, ``train``, ``load_agent``,
``replay``, ``postevaluate``, ``compare``. Importing the package loads none of the training
code; each function imports what it needs.
"""

from .api import compare, load_agent, load_config, postevaluate, replay, train

__version__ = "0.1.0"

__all__ = ["load_config", "train", "load_agent", "replay", "postevaluate", "compare"]

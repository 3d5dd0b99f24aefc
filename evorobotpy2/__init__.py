"""evorobotpy2: evolutionary robotics from ini files, compatible with Stefano Nolfi's
evorobotpy2, with the variants of Milano & Nolfi's study (super-symmetric OpenAI-ES, action
noise policy modes)."""

__version__ = "0.1.0"

"""Build and install evorobotpy2: the library, its Cython network, the xenvs environments
and the command-line scripts in bin/."""

import numpy as np
from Cython.Build import cythonize
from setuptools import Extension, find_packages, setup


def numpy_extension(name: str) -> Extension:
    """A Cython module using numpy's C API, built from the .pyx beside its package."""
    return Extension(
        name,
        [name.replace(".", "/") + ".pyx"],
        include_dirs=[np.get_include()],
        extra_compile_args=["-O3"],
        # libm linked in: its functions bind to their current versions (exp@GLIBC_2.29 and
        # the like), not to the oldest ones an unlinked reference gets (exp@GLIBC_2.2.5, a
        # wrapper around the same function that sets errno: 9% of an ErDpole run)
        libraries=["m"],
        define_macros=[("NPY_NO_DEPRECATED_API", "NPY_1_7_API_VERSION")],
    )


extensions = [
    numpy_extension("evorobotpy2.net"),
    numpy_extension("xenvs._walker_math"),
    numpy_extension("xenvs.er._core"),
    # evonet's networks stepping the compiled worlds without Python between them (it
    # cimports both: net.pxd, xenvs/er/_core.pxd)
    numpy_extension("evorobotpy2._fastrollout"),
]

setup(
    name="evorobotpy2",
    version="0.1.0",
    description=(
        "evorobotpy2-compatible evolutionary robotics: OpenAI-ES (standard and super-symmetric), "
        "Cython evonet, gymnasium PyBullet locomotors"
    ),
    long_description=open("README.md", encoding="utf-8").read(),
    long_description_content_type="text/markdown",
    license="MIT",
    python_requires=">=3.10",
    packages=find_packages(include=["evorobotpy2", "evorobotpy2.*", "xenvs", "xenvs.*"]),
    ext_modules=cythonize(
        extensions,
        language_level=3,
        compiler_directives={"boundscheck": False, "wraparound": False, "cdivision": True},
    ),
    # The ini files (ini/ in a checkout is a link to evorobotpy2/ini): reproduce.py finds
    # the study's conditions in the installed package.
    # xenvs/er/samples: evorobotpy2's sampled sensor tables, data under its GPL-3.0 licence
    # (its LICENSE-evorobotpy2 and README beside them), which the Er environments read.
    package_data={
        "evorobotpy2": ["*.pyx", "*.pxd", "ini/*.ini", "ini/study/*.ini"],
        "xenvs": ["*.pyx", "er/*.pyx", "er/*.pxd", "er/samples/*"],
    },
    scripts=[
        "bin/es.py",
        "bin/plotstat.py",
        "bin/plotave.py",
        "bin/plotmatrix.py",
        "bin/postevaluate.py",
        "bin/compare.py",
        "bin/reproduce.py",
        "bin/video.py",
        "bin/heatmap.py",
    ],
    install_requires=[
        "numpy>=1.23",
        "gymnasium[box2d]>=1.0",
        "pybullet>=3.2.5",
        "matplotlib>=3.5",
        "pillow>=9",  # the Er worlds' frames (matplotlib needs it too)
        "scipy>=1.9",
        "mpi4py>=4.0",
        "mpich",
        # Slime Volley: the package, and what it imports at load time
        "slimevolleygym",
        "gym",
        "opencv-python-headless",
    ],
    extras_require={
        "test": ["pytest>=7", "ruff"],
        # Install the CPU build of torch first (pip install torch==2.13.0 on these machines).
        "rl": ["stable-baselines3>=2.0", "torch"],
        # Videos: imageio-ffmpeg's wheel carries the ffmpeg binary.
        "video": ["imageio>=2.30", "imageio-ffmpeg>=0.5"],
        # Atari: ale-py ships the ROMs; the convolutional policy runs in torch (its CPU build
        # first, as for the rl extra).
        "atari": ["ale-py>=0.9", "torch"],
        # TensorBoard events of every run: tensorboardX writes them (no torch or TensorFlow
        # needed), tensorboard shows them (and is stable-baselines3's writer).
        "tensorboard": ["tensorboardX>=2.6", "tensorboard>=2.10"],
    },
    zip_safe=False,
)

"""The one compiled part: the nearest-neighbour kernel (tamp/motion/planners/_nearest.c).

Optional: without a C compiler the build goes on, and the planners use the numpy scan and scipy's KD-tree,
which answer the same nearest nodes, more slowly on large trees (tamp.motion.planners.neighbours says which).
Everything else is in pyproject.toml.
"""

from setuptools import Extension, setup

setup(ext_modules=[Extension("tamp.motion.planners._nearest", ["tamp/motion/planners/_nearest.c"],
                             extra_compile_args=["-O2"], optional=True)])

"""csgc: describe humanoid object manipulation by Contact States Graphs and execute it.

Implements Nozawa et al., "Description and Execution of Humanoid's Object Manipulation
based on Object-environment-robot Contact States". See docs/architecture.md.
"""

__version__ = "0.1.0"

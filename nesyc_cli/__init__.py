"""nesyc: learn action rules as clingo programs, plan with them, and re-learn when the world changes."""

__version__ = "0.1.0"

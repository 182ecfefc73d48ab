"""YAML finite-state machines that drive the humanoid (docs/fsm.md).

Modules: expr (the safe expression language, shared with the planner), model (dataclasses),
loader/io (YAML in and out), validate, compiler, runner, graph, plot, cli.
"""

"""DAC-MDP planning: a finite MDP from transition data, solved exactly, lifted by neighbours.

task (the *.plan.yaml format) -> collect (random directives on the MHC, relabelling) ->
dataset (TransitionDataset) -> dacmdp (build_mdp) -> solve (VI / PI) -> policy (LiftedPolicy,
its .npz) -> fsm_bridge (the plan as an FSM of the FSM engine) -> cli (`mhc plan`).
to_fsm has engine-neutral exports. docs/planning.md describes the whole.
"""

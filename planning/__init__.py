"""DAC-MDP planning: a finite MDP from transition data, solved exactly, lifted by neighbours.

dataset (TransitionDataset, relabelling) -> dacmdp (build_mdp) -> solve (VI / PI)
-> policy (LiftedPolicy, its .npz) -> to_fsm (FSM descriptions).
"""

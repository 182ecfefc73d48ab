"""Training the MHC: networks, rollout storage, PPO, the runner (collect -> update -> log -> save)."""

"""Evaluation: the paper's metrics (section 6) and the suites built on them."""

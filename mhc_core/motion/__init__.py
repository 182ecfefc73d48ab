"""Motion data: clips -> kinematics -> the paper's channels -> the motion library."""

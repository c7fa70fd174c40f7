"""The agents of Section 3: Random, TD-Learning, Q-Learning, the Go-Explore variants and PPO."""

"""The trajectory table (one row per sample, the same columns for trials and simulations) and the
curves computed from it (hand distance, speed, acceleration, jerk, COM displacement …)."""

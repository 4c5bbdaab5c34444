"""Design approaches: each study kind's solve step (staging, trajectory, ...)."""

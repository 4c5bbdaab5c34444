"""Post-processing: solution extraction, derived quantities, re-simulation (no plotting here)."""

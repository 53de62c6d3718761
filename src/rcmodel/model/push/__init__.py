"""The push-recovery model family: pushes, recoveries and a speed that varies within each stroke."""

"""Extended Social MDPs grounded in MuJoCo."""

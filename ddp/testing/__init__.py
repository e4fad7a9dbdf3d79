"""Testing support: the ``ddp`` pytest plugin (fixtures for closed-loop scenario runs)."""

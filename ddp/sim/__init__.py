"""The simulated world: arena files (``arena``), the robot and its sensors (``robot``),
vectorized ray casting (``raycast``), the pymunk world with ground truth (``world``) and,
separately, pictures (``render``; the rest never imports a GUI)."""

# The paper scenario with the robot in MuJoCo on a slippery floor: wheel-floor friction
# coefficient 0.05, so the wheels slip whenever the rim force exceeds 5 % of the wheel's load
# (the figure-eight's accelerations and the saturated start-up torques need more), and the
# no-slip constraint (2) that the controller's model is built on no longer holds.
# Measured with `nadc sim --scenario deploy/scenarios/mujoco-slippery.yaml --controller both`
# (see README "Results").
plant:
  engine: mujoco
  floor_friction: 0.05

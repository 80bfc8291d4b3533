# The paper scenario with the robot in MuJoCo (plant_sim/mujoco/README.md): contacts with a
# floor of friction coefficient 1, two frictionless ball casters, the paper's robot
# parameters. Measured with `nadc sim --scenario deploy/scenarios/mujoco.yaml --controller
# both` (see README "Results").
plant:
  engine: mujoco

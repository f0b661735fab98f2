# The Bullet youBot world: a KUKA youBot arm with its two-finger gripper on a fixed base
# beside a table, with a box on the table to grasp and lift. An agent-style file with only a
# world section, so `lida validate` checks it, `lida world probe` runs it, and agents reuse
# the same block. Every value below is the default; docs/youbot_world.md explains each one.
#
#   lida validate config/worlds/youbot.yaml
#   lida world probe config/worlds/youbot.yaml --out probe-out
name: youbot-world
description: youBot arm, table and a 0.2 kg box (the paper experiments lift 0.1, 0.2 and 0.3 kg)
seed: 0
ticks:
  count: 600                     # 10 s of simulated time
  duration_s: 0.016666666666666666  # one world tick: dt x substeps_per_tick = 4/240 s
world:
  type: youbot
  params:
    # Relative paths are looked up against this file's directory, the current directory, then
    # the bundled files (worlds/youbot/urdf; share/lida/youbot when installed).
    urdf: youbot_arm.urdf
    dt: 0.004166666666666667     # s, at most 1/240
    substeps_per_tick: 4
    solver_iterations: 50
    solver_residual_threshold: 0.0  # N^2 s^2; 0: every iteration runs
    gravity: [0.0, 0.0, -9.81]   # m/s^2
    arm_base: {xyz: [0.0, 0.0, 0.10], rpy: [0.0, 0.0, 0.0]}  # m, rad: 0.10 m above the table top
    tip_link: gripper_palm_link
    tip_offset: [0.004, 0.0, 0.092]  # m, midpoint between the fingertips
    initial_joint_positions: [2.9670597, 1.2172946, -0.85531322, 3.154857, 2.9234265]  # rad
    link_friction: 0.5
    servo:
      kp: [25.0, 25.0, 15.0, 8.0, 0.3]     # N m/rad
      kd: [3.42, 3.15, 2.57, 0.971, 0.0134]  # N m s/rad: critically damped at the grasp with 0.3 kg
      gravity_compensation: true           # the arm's own weight only, not the payload's
    gripper:
      finger_joints: [gripper_finger_joint_l, gripper_finger_joint_r]
      force: 10.0                          # N per finger (the URDF's finger effort is 10 N)
      speed: 0.05                          # m/s
      friction: 1.0
      fixed_constraint_grasp: false        # grasps are held by friction
    table:
      size: [0.40, 0.60, 0.04]             # m; top at z = 0
      pose: {xyz: [0.32, 0.0, -0.02], rpy: [0.0, 0.0, 0.0]}
      friction: 0.5
    object:
      size: [0.02, 0.02, 0.05]             # m
      mass: 0.2                            # kg; a trial's object.mass replaces it
      friction: 1.0
      pose: {xyz: [0.22, 0.0, 0.025], rpy: [0.0, 0.0, 0.0]}
    noise:
      joint_position: 0.0005               # rad
      joint_velocity: 0.005                # rad/s
      gripper_opening: 0.0001              # m
      finger_force: 0.05                   # N
    faults:
      max_joint_speed_ratio: 2.0           # x the URDF speed limit
      max_finger_speed: 10.0               # m/s
      object_below_table_margin: 0.0       # m
    seed: 1

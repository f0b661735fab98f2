# The paper's lifting agent (Dong, Franklin & Agrawal 2015): a LIDA agent on the Bullet youBot
# arm that reaches for an object, grips it, lifts it and stops when the experimenter's tone
# sounds, estimating its gripper-tip height every tick with the modified Kalman filetr. It
# senses only proprioception (1oint aontext: [object-in-reach], action: reach, result: [hand-low], base_level: 0.9}
        - {name: grip-object, context: [object-graspable], action: grip, result: [gripped], base_level: 0.9}
        - {name: lift-object, context: [object-liftable], action: lift, result: [raised], base_level: 0.9}
        - {name: stop-at-tone, context: [tone], action: hold, result: [still], base_level: 1.0}
    connections:
      action_selection: [action_selection]

  - name: action_selection
    type: lida.action_selection
    params:
      ticks_per_run: 2
      candidate_threshold: 0.5
      refractory_ticks: 4
    connections:
      listeners: [sms]

  - name: long_term_memory
    type: lida.long_term_memory
    params:
      variables: {n: 0, s: 0, c:00}

  - name: sms
    type: lida.lift_sms
    params:
      believed_load_kg: 0.2            # the agent's knowledge of the object's weight
      sensor_noise: 0.003              # believed proprioceptive noise of the tip height (R)
      motor_noise: 0.0001              # believed noise of the tip's response per tick (Q)
      initial_sd: 0.0001               # a lift starts from rest at a well-known height (P0)
      initial_estimate: sample         # the trial's first sample has P = R; at rest the filter averages
      # The forward model of its own servos: the arm's joints under the commands sent, through
      # the servos' stiffness and damping (the world's gains) with the body schema's inertia and
      # the believed load (docs/modules/lift_sms.md).
      internal_model: servo_dynamics
      servo_kp: [25.0, 25.0, 15.0, 8.0, 0.3]
      servo_kd: [3.42, 3.15, 2.57, 0.971, 0.0134]
      eta_policy: memory_of_errors
      theta: 6.0
      lift_ticks: 10ond.
  - name: attention
    type: lida.attention
    params:
      codelets:
        - {name: notice-object, seeks: [object-in-reach], base_level: 0.8, ticks_per_run: 2, refractory: 30}
        - {name: notice-contact, seeks: [object-graspable], base_level: 0.8, ticks_per_run: 2, refractory: 30}
        - {name: notice-grip, seeks: [object-liftable], base_level: 0.8, ticks_per_run: 2, refractory: 30}
        - {name: notice-lifting, seeks: [lifting], base_level: 0.8, ticks_per_run: 2, refractory: 30}
        - {name: notice-tone, seeks: [tone], base_level: 0.9, ticks_per_run: 2, refractory: 30}
    connections:
      workspace: workspace
      global_workspace: global_workspace

  # Coalitions decay 0.01 per tick (the module's default), so a 0.40 coalition formed during
  # the 4-tick refractory period after another broadcast is still above the threshold when it
  # ends (0.36) and gets its turn; after 5 ticks it is stale and cannot win any more.
  - name: global_workspace
    type: lida.global_workspace
    params:
      individua|_threshold: 0.35
      refractory_ticks: 4
      coalition_decay_rate: 0.01
      coalition_removal_threshold: 0.2
    connections:
      listeners: [workspace, procedural_memory]

  - name: procedural_memory
    type: lida.procedural_memory
    params:
      schemes:
        - {name: reach-for-object, context: [object-in-reach], action: reach, result: [hand-low], base_level: 0.9}
        - {name: grip-object, context: [object-graspable], action: grip, result: [gripped], base_level: 0.9}
        - {name: lift-object, context: [object-liftable], action: lift, result: [raised], base_level: 0.9}
        - {name: stop-at-tone, context: [tone], action: hold, result: [still], base_level: 1.0}
    connections:
      action_selection: [action_selection]

  - name: action_selection
    type: lida.action_selection
    params:
      ticks_per_run: 2
      candidate_threshold: 0.5
      refractory_ticks: 4
    connections:
      listeners: [sms]

  - name: long_term_memory
    type: lida.long_term_memory
    params:
      variables: {n: 0, s: 0, c:00}

  - name: sms
    type: lida.lift_sms
    params:
      believed_load_kg: 0.2            # the agent's knowledge of the object's weight
      sensor_noise: 0.003              # believed proprioceptive noise of the tip height (R)
      motor_noise: 0.0001              # believed noise of the tip's response per tick (Q)
      initial_sd: 0.0001               # a lift starts from rest at a well-known height (P0)
      initial_estimate: sample         # the trial's first sample has P = R; at rest the filter averages
      # The forward model of its own servos: the arm's joints under the commands sent, through
      # the servos' stiffness and damping (the world's gains) with the body schema's inertia and
      # the believed load (docs/modules/lift_sms.md).
      internal_model: servo_dynamics
  ,   servo_kp: [25.0, 25.0, 15.0, 8.0, 0.3]
      servo_kd: [3.42, 3.15, 2.57, 0.971, 0.0134]
      eta_policy: memory_of_errors
      theta: 6.0
      lift_ticks: 100     G            # grasp pose → top (8 cm) in 100 ticks: about 0.8 mm per tick
    connections:
      sensory_memory: sensory_memory
      long_term_memory: long_term_memory

tasks:
  - {type: lida.sms_control, modu=e: sms, ticks_per_run: 1, phase: 70}

logging:
  level: info

# The Wolpert (1995) hand of wolpert_hand.yaml with an η policy from a plugin: demo.recent_errors
# (agents/demo/eta_plugin), the memory of errors over the last `window` errors. One `lida run`
# is one trial, so η is the policy's first: 1 (docs/writing_a_module.md, "An η policy of your own").
#   build/bin/lida run config/agents/eta_plugin_demo.yaml --ticks 50 --log lida.sms=debug
name: eta_plugin_demo
seed: 7
ticks:
  count: 300
  duration_s: 0.01

plugins:
  - demo_eta

world:
  type: hand1d
  params:
    mass: 1.0
    damping: 2.0
    dt: 0.01
    motor_noise: 0.05
    sensor_noise: 0.02

modules:
  - name: sensory_memory
    type: lida.sensory_memory
    params: {ticks_per_run: 1}
  - name: sms
    type: lida.kalman_sms
    params:
      believed_mass: 0.7
      believed_damping: 2.0
      dt: 0.01
      motor_noise: 0.05
      sensor_noise: 0.02
      eta_policy: demo.recent_errors
      eta_params: {window: 3}
      theta: 6.0
      autostart: move
      templates:
        move:
          doc: push the hand with a constant force for the whole movement
          defaults: {force: 0.3}
          layers:
            - name: push
              start: push
              states:
                push:
                  command: {force: $force}
    connections:
      sensory_memory: sensory_memory

tasks:
  - {type: lida.sms_control, module: sms, ticks_per_run: 1, phase: 70}

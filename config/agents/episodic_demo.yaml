# The demo agent (config/agents/demo.yaml) with episodic memory: every broadcast is stored in a
# transient episodic memory (tem), consolidated every 50 ticks into a declarative memory (dm);
# every 15 ticks the workspace cues both with its CSM's nodes of activation >= 0.4, and what
# they recall beyond the cue enters the CSM through the episodic buffer
# (docs/modules/episodic_memory.md).
#   build/bin/lida run config/agents/episodic_demo.yaml --trace /tmp/episodic.jsonl
#   grep -E '"(cue|local_association|consolidation)"' /tmp/episodic.jsonl
name: episodic_demo
description: The demo agent with a transient episodic memory and a declarative memory, cued by the workspace.
seed: 42
ticks:
  count: 500
  duration_s: 0.05
  cycle_event: broadcast

world:
  type: demo.reach_lift
  params:
    tick_s: 0.05
    object_x: 0.5
    tone_tick: 220
    sensor_noise: 0.0005

modules:
  - name: sensory_memory
    type: lida.sensory_memory
    params: {ticks_per_run: 1}

  - name: pam
    type: lida.pam
    params:
      nodes:
        - {label: hand-free}
        - {label: contact}
        - {label: gripped}
        - {label: tone, incentive_salience: 1.0}
      detectors:
        - {node: hand-free, channel: touching, op: "<", value: 0.5}
        - {node: contact, channel: touching, op: ">", value: 0.5}
        - {node: gripped, channel: holding, op: ">", value: 0.5}
        - {node: tone, channel: tone, op: ">", value: 0.5}
      percept_threshold: 0.5
      decay_rate: 0.2
      detector_ticks_per_run: 1
      percept_ticks_per_run: 2
    connections:
      sensory_memory: sensory_memory
      percept_listeners: [workspace]

  - name: workspace
    type: lida.workspace
    params:
      ticks_per_run: 2
      decay_rate: 0.1
      removal_threshold: 0.3
      cue_ticks_per_run: 15
      cue_threshold: 0.4
      structure_building:
        - {name: want-object, requires: [hand-free], absent: [gripped, tone], adds: object-wanted}
        - {name: can-grip, requires: [contact], absent: [gripped, tone], adds: object-graspable}
        - {name: can-lift, requires: [gripped], absent: [tone], adds: object-liftable}
    connections:
      cue_listeners: [tem, dm]

  - name: tem
    type: lida.transient_episodic_memory
    params:
      decay_ticks: 100
      decay_factor: 0.5
      consolidation_ticks: 50
    connections:
      local_association_listeners: [workspace]
      consolidate_to: dm

  - name: dm
    type: lida.declarative_memory
    params:
      decay_ticks: 2000
    connections:
      local_association_listeners: [workspace]

  - name: attention
    type: lida.attention
    params:
      codelets:
        - {name: notice-object, seeks: [hand-free, object-wanted], base_level: 0.8, ticks_per_run: 2, refractory: 30}
        - {name: notice-contact, seeks: [contact, object-graspable], base_level: 0.8, ticks_per_run: 2, refractory: 30}
        - {name: notice-grip, seeks: [gripped, contact, object-liftable], base_level: 0.8, ticks_per_run: 2, refractory: 30}
        - {name: notice-tone, seeks: [tone], base_level: 0.9, ticks_per_run: 2, refractory: 30}
    connections:
      workspace: workspace
      global_workspace: global_workspace

  - name: global_workspace
    type: lida.global_workspace
    params:
      individual_threshold: 0.35
      refractory_ticks: 10
      coalition_decay_rate: 0.05
      coalition_removal_threshold: 0.2
    connections:
      listeners: [workspace, procedural_memory, tem]

  - name: procedural_memory
    type: lida.procedural_memory
    params:
      schemes:
        - {name: reach-for-object, context: [object-wanted], action: reach, result: [contact], base_level: 0.9}
        - {name: grip-object, context: [object-graspable], action: grip, result: [gripped], base_level: 0.9}
        - {name: lift-object, context: [object-liftable], action: lift, result: [lifted], base_level: 0.9,
            arguments: {speed: 0.05, height: 0.3}}
        - {name: stop-at-tone, context: [tone], action: stop, result: [still], base_level: 1.0}
    connections:
      action_selection: [action_selection]

  - name: action_selection
    type: lida.action_selection
    params:
      ticks_per_run: 2
      candidate_threshold: 0.5
      refractory_ticks: 6
    connections:
      listeners: [sensory_motor]

  - name: sensory_motor
    type: lida.sensory_motor_system
    params:
      templates:
        reach:
          doc: move over the object, then down until the hand touches it
          defaults: {speed: 0.2, tolerance: 0.004}
          layers:
            - name: align              # bottom: line up in x, hold the height
              start: aim
              states:
                aim:
                  command: {hand_vx: 0, hand_vz: 0}
                  transitions:
                    - {when: "object_offset > $tolerance", to: right}
                    - {when: "object_offset < -$tolerance", to: left}
                right:
                  command: {hand_vx: $speed, hand_vz: 0}
                  transitions:
                    - {when: "object_offset <= $tolerance", to: aim}
                left:
                  command: {hand_vx: -$speed, hand_vz: 0}
                  transitions:
                    - {when: "object_offset >= -$tolerance", to: aim}
            - name: descend            # top: once over the object, suppress hand_vz to go down
              start: wait
              states:
                wait:
                  transitions:
                    - when: ["object_offset <= $tolerance", "object_offset >= -$tolerance"]
                      to: lower
                lower:
                  command: {hand_vz: -$speed}
                  transitions:
                    - {when: "touching == 1", to: contact}
                    - {when: "object_offset > $tolerance", to: wait}
                    - {when: "object_offset < -$tolerance", to: wait}
                contact:
                  command: {hand_vx: 0, hand_vz: 0}
                  done: true
        grip:
          doc: close the gripper on the object; give up (and open) after a timeout
          defaults: {timeout: 20}
          layers:
            - name: close
              start: closing
              states:
                closing:
                  command: {grip: 1, hand_vx: 0, hand_vz: 0}
                  transitions:
                    - {when: "holding == 1", to: held}
                    - {after: $timeout, to: missed}
                held:
                  command: {grip: 1}
                  done: true
                missed:
                  command: {grip: 0}
                  done: true
        lift:
          doc: raise the held object up to a ceiling; stop rising if it slips
          defaults: {speed: 0.1, height: 0.3}
          layers:
            - name: raise              # bottom: go up with the gripper closed
              start: up
              states:
                up:
                  command: {grip: 1, hand_vx: 0, hand_vz: $speed}
                  transitions:
                    - {when: "hand_z >= $height", to: top}
                top:
                  command: {hand_vz: 0}
                  done: true
            - name: guard              # top: suppress the climb when the object is lost
              start: check
              states:
                check:
                  transitions:
                    - {when: "holding == 0", to: lost}
                lost:
                  command: {hand_vz: 0}
                  done: true
        stop:
          doc: halt the hand where it is, keeping hold of the object
          layers:
            - name: halt
              start: halt
              states:
                halt:
                  command: {hand_vx: 0, hand_vz: 0, grip: 1}
                  done: true
    connections:
      sensory_memory: sensory_memory

tasks:
  - {type: lida.sms_control, module: sensory_motor, ticks_per_run: 1, phase: 70}

logging:
  level: info

# The paper's experiment 1 (Fig. 2: η fixed at 1, no memory of errors) over the load the lifting
# agent believes it lifts. The object weighs 0.3 kg and config/agents/lifting.yaml believes
# 0.2 kg; with a belief of 0.3 kg the internal model is right and the within-trial
# overestimation should all but vanish. A reduced protocol (4 blocks of the 60 durations, exp1
# only) keeps each point to a few seconds on 2 cores (docs/sweeps.md).
#   build/bin/lida sweep config/sweeps/paper_load.yaml --out results/sweeps/paper_load --threads 2
name: paper-believed-load
experiment: ../experiments/paper.yaml
set: ["protocol.params.experiments=[exp1]", protocol.params.blocks=4, agent.logging.level=warn]
grid:
  agent.modules.sms.params.believed_load_kg: [0.1, 0.2, 0.25, 0.3, 0.4]
summary: [fig2.peak_error_m, fig2.peak_duration_ticks, fig2.share_overestimated, fig2.error_at_max_duration_m,
          checks.fig2_overestimation.status]
plot: {x: agent.modules.sms.params.believed_load_kg, y: [fig2.peak_error_m, fig2.share_overestimated]}

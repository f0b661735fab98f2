# The Wolpert (1995) experiment over the mass the agent's internal model believes the hand has
# (the hand weighs 1 kg; config/agents/wolpert_hand.yaml believes 0.7 kg): the lighter the
# belief, the more the estimate runs ahead of the hand. A quick sweep: 6 points of 240
# movements at η = 1, a few seconds in all (docs/sweeps.md).
#   build/bin/lida sweep config/sweeps/wolpert_mass.yaml --out results/sweeps/wolpert_mass --threads 2
name: wolpert-believed-mass
experiment: ../experiments/wolpert1995.yaml
set: [protocol.params.movements=240, "protocol.params.etas=[1.0]", agent.logging.level=warn]
grid:
  agent.modules.sms.params.believed_mass: [0.5, 0.6, 0.7, 0.8, 0.9, 1.0]
summary: [peak_bias_m, peak_bias_duration_s, variance_plateau_m2, checks.overestimation.passed, passed]
plot: {x: agent.modules.sms.params.believed_mass, y: [peak_bias_m, variance_plateau_m2]}

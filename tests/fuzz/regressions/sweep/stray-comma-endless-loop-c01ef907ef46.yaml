# The paper's two experiments (config/experiments/paper.yaml, the paper's counts: 40 blocks,
# 25 sequences per switching rate, and the η = 1 control) at 10 master seeds. Each seed changes
, 10]
summary: [passed, checks_failed,
          checks.fig2_overestimation.status, checks.fig2_peak_window.status, checks.fig2_decline.status,
          checks.fig2_decline_monotone.status, checks.fig2_overestimation_all.status,
          checks.fig3_peak_order.status, checks.fig3_peak_order.margin,
          checks.fig3_mean_order.status, checks.fig3_mean_order.margin,
          checks.fig3_eta_extremes.status, checks.fig3_overestimation.status, checks.fig3_decline.status,
          checks.fig3_overestimation_all.status,
          checks.fig3_separation.status, checks.fig3_separation.margin,
          checks.fig3_control_flat.status, checks.grasp_slip.status,
          fig2.peak_duration_ticks, fig2.peak_error_m]
plot: false

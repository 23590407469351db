"""The accuracy study's plans: what the error stage runs (docs/design/accuracy.md, "Sizes").

full: the study. tiny: a seconds-long case for the tools' own test (tests/python)."""

PLANS = {
    "full": dict(
        # 30 x 15 x 15, k = 3: N = 1289 / 3868 / 5995 grains at phi 0.10 / 0.30 / 0.465.
        box="[30,15,15]", k=3, mu=0.1, xi=1.0, prep=10.0, series=0.1,
        burn=4.0,     # the burn-in from the t = 0 state (dt 0.0005, guard 2): the seed's steady state
        window=6.0,   # every variant's run from that state
        discard=1.0,  # V_s and T_s average over [discard, window]
        dts=[0.00025, 0.0005, 0.001], dts_large_force=[0.000125, 0.00025, 0.0005, 0.001],
        large_force=2500.0, guards=[0, 2],
        target=0.005,  # the 95% half-width the seed count aims at (relative)
        # Seeds: the cap is the budget (about 70 minutes of one core for the whole stage); phi 0.465
        # costs about 5x phi 0.30 a seed and gets half the seeds.
        seeds_pilot=8, seeds_max={0.10: 32, 0.30: 32, 0.465: 16},
        cases=[(0.10, 20.0), (0.10, 500.0), (0.10, 2500.0),
               (0.30, 20.0), (0.30, 500.0), (0.30, 2500.0),
               (0.465, 100.0), (0.465, 500.0), (0.465, 2500.0)],
        elastic=dict(phis=[0.30, 0.465], box="[30,15,15]", k=3, seeds=2, duration=10.0, series=0.1,
                     dts=[0.00025, 0.0005, 0.001]),
    ),
    "tiny": dict(
        box="[10,6,6]", k=3, mu=0.1, xi=1.0, prep=0.2, series=0.1,
        burn=0.2, window=0.4, discard=0.1,
        dts=[0.0005, 0.001], dts_large_force=[0.0005, 0.001], large_force=1e9, guards=[0, 2],
        target=0.005, seeds_pilot=3, seeds_max=3,
        cases=[(0.30, 20.0)],
        elastic=dict(phis=[0.30], box="[10,6,6]", k=3, seeds=1, duration=0.4, series=0.1, dts=[0.0005, 0.001]),
    ),
}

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
        # Seeds: the cap is the budget. At F = 500 and 2500 it is what a 0.5% half-width of V_s
        # costs, sized from the 32-seed (16 at phi 0.465) run's relative sd of V_s (1.2-3.1%) and
        # pair correlations (-0.2 to 0.4): n = (2 t sqrt(2) sd / 0.005)^2 (docs/design/accuracy.md,
        # "Seeds"); phi 0.465 at F = 500 (sd 3.1%, 300 seeds) is held at 96. At the Stokes forces V_s
        # needs thousands of seeds and is reported as a bound at 32 (16 at phi 0.465, whose seed
        # costs about 5x phi 0.30's).
        seeds_pilot=8,
        seeds_max={0.10: 32, 0.30: 32, 0.465: 16,
                   (0.10, 500.0): 250, (0.10, 2500.0): 200, (0.30, 500.0): 96, (0.30, 2500.0): 90,
                   (0.465, 500.0): 96, (0.465, 2500.0): 48},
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

"""S1 static solves, gerstmayr_irschik gauss_5_3 against lobatto_3_3, side by side.

    PYTHONPATH=build/python /usr/bin/python3 benchmarks/lobatto_s1_timing.py   # ~0.3 s

Cantilever L = EI = 1, EA L^2/EI = 1e9, tip force (0, -3.7), 10 load steps, Newton. The
rules alternate within each repetition, so load drifts hit both alike. Time: the result's
wall_time (the solve with its setup), median of 5.
"""

import statistics

import ancf

RULES = ("gauss_5_3", "lobatto_3_3")
ELEMENTS = (16, 64, 256)
REPETITIONS = 5


def model(elements, rule):
    b = ancf.ModelBuilder()
    c = b.add_beam("c", direction=(1, 0), length=1, elements=elements, EA=1e9, EI=1,
                   formulation="gerstmayr_irschik", quadrature=rule)
    b.add_support("clamp", b.start(c))
    b.add_load("force", node=b.end(c), value=(0, -3.7))
    return b.build(), b.end(c)


print("| elements | rule | status | iterations | tip uy | wall time [ms] | lobatto / gauss |")
print("|---|---|---|---|---|---|---|")
for n in ELEMENTS:
    models = {rule: model(n, rule) for rule in RULES}
    times = {rule: [] for rule in RULES}
    results = {}
    for _ in range(REPETITIONS):
        for rule in RULES:
            results[rule] = ancf.solve_static(models[rule][0], load_steps=10, solver="newton")
            times[rule].append(results[rule].wall_time)
    medians = {rule: statistics.median(times[rule]) for rule in RULES}
    for rule in RULES:
        r = results[rule]
        uy = r.displacement(models[rule][1])[-1][1]
        ratio = f"{medians['lobatto_3_3'] / medians['gauss_5_3']:.2f}" if rule == RULES[1] else ""
        print(f"| {n} | {rule} | {r.status} | {r.iterations} | {uy:.6f} | "
              f"{1e3 * medians[rule]:.2f} | {ratio} |")

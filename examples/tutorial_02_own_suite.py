"""
A suite of one's own: learners x strategies x seeds, scored
===========================================================

A suite is a grid of scenes, lights, people, learners and query strategies, run over paired
seeds: every learner and strategy of a seed sees the same objects and the same answers. It is
a ``[suite]`` table of fields in a TOML file (or :func:`colourgym.bench.make_suite`'s
overrides of a registered one), run by ``colourgym bench --suite FILE`` or, as here, from
Python.
"""

# %%
# The suite: two learners, two strategies, three seeds at dusk on the totems, in features
# mode (the patch sampler, no GL), 20 answers each.
import tempfile
from pathlib import Path

from colourgym.bench import format_table, load_suite, plot_curves, run_suite, summarise

toml = """
[suite]
name = "dusk-knn"
scenarios = ["totems"]
regimes = ["dusk"]
oracles = ["person"]
learners = ["paper-knn", "knn"]
strategies = ["random", "margin"]
n_seeds = 3
budget = 20
n_pool = 60
n_test = 80
checkpoints = [5, 10, 20]
obs_mode = "features"

[suite.learner_options.knn]
n_neighbors = 3
"""
folder = Path(tempfile.mkdtemp())
(folder / "dusk-knn.toml").write_text(toml)
suite = load_suite(folder / "dusk-knn.toml")
print(suite.n_runs, "runs")

# %%
# Run it: one row per run and answer, in a fixed order whatever the workers.
rows, seconds = run_suite(suite, base_seed=0, workers=1)
print(f"{len(rows)} rows in {seconds:.1f} s")
print(format_table(summarise(rows, suite), suite))

# %%
# The learning curves: the mean over seeds with a 95 % interval, one colour per learner and
# one line style per strategy.
import matplotlib.pyplot as plt

plot_curves(rows, suite, folder / "curves.png")
plt.figure(figsize=(7, 4))
plt.imshow(plt.imread(folder / "curves.png"))
plt.axis("off")

"""
The teaching station's session, from Python
===========================================

``colourgym teach --source scene:totems --session day1`` serves the seed paper's teaching GUI
in a browser: a person outlines a region, names it, and presses Add and Train. Behind the page
is a session folder, :class:`colourgym.teach.TeachSession`: each answer is synced to disk
before it is acknowledged, Train refits the model and writes it as a model file, and the
answers are a dataset that ``colourgym pretrain --data`` reads. Here a simulated person plays
the crew member at the page.
"""

# %%
import tempfile
from pathlib import Path

import numpy as np

from colourgym.oracle import make_oracle
from colourgym.teach import SceneSource, TeachSession
from colourgym.utils import spawn_streams

folder = Path(tempfile.mkdtemp()) / "day1"
source = SceneSource("totems", "noon", seed=0, width=320, height=240)
person = make_oracle("person")
rng = np.random.default_rng(0)
with TeachSession(folder) as session:
    for _ in range(4):  # four frames; every object of each named by the person
        frame = source.grab()
        scene = source.scenario.sample(spawn_streams(frame.info["scene_seed"]).scene)
        for region in frame.regions:
            answer = person.ask(scene, region["object"], rng)
            if answer.term is not None:
                session.add(frame.image, region["mask"], answer.term, info=frame.info)
    result = session.train()
source.close()
print(f"{result.n_answers} answers; K = {result.k}, validation accuracy "
      f"{result.validation_accuracy:.2f}")  # fmt: skip

# %%
# The folder: the answers as an image-folder dataset, the trained model file.
print(sorted(p.name for p in folder.iterdir()))
from colourgym.deploy import read_samples

samples = read_samples(folder / "answers")
print(f"{len(samples.labels)} samples read back: {sorted(set(samples.labels))}")

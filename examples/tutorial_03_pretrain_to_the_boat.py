"""
Pre-train in simulation, carry one file to the boat, top it up
==============================================================

A boat team pre-trains a colour model on simulated objects named by simulated people, across
the day's light, carries one model file to the boat, names the regions of camera frames with
it, and tops it up with a few of the crew's answers (the seed paper's Add and Train).
"""

# %%
# Pre-train: 800 objects over the totems and buoys at noon, golden hour and dusk, named by
# 20 members of a simulated population. ``colourgym pretrain`` is the same from the shell.
import tempfile
from pathlib import Path

import numpy as np

from colourgym.deploy import ColourNamer, pretrain, save_model

model = pretrain(["totems", "buoys"], ["noon", "golden-hour", "dusk"], learner="paper-knn",
                 n=800, seed=0)  # fmt: skip
path = save_model(model, Path(tempfile.mkdtemp()) / "boat.cgm")
print(f"{path.name}: {path.stat().st_size / 1024:.0f} KiB, {len(model.names)} names")

# %%
# On the boat: the file is checked as it loads (it holds arrays and JSON, never a pickle),
# and the learner is refitted from its samples.
from colourgym.render import PyrenderRenderer
from colourgym.scene import make_scenario

namer = ColourNamer.load(path, lut_cells=64)
scene = make_scenario("buoys", regime="golden-hour").sample(np.random.default_rng(3))
with PyrenderRenderer() as renderer:  # at the scenario camera's size
    frame = renderer.render(scene, np.random.default_rng(4))
truth = [obj.attributes.get("paint", obj.kind) for obj in scene.objects]  # its paint
for i, mask in enumerate(frame.named_masks):  # one mask per object: its named surface
    if mask.any():
        naming = namer.name(frame.image, mask)
        print(f"object {i} ({truth[i]} paint): named {naming.name} ({naming.confidence:.2f})")

# %%
# The frame, as the camera gave it.
import matplotlib.pyplot as plt

plt.figure(figsize=(6, 4.5))
plt.imshow(frame.image)
plt.axis("off")

# %%
# Top it up: a person (here a simulated one) says what each region is, and the model is
# refitted on the samples and the answers (K chosen again on a 3:1 split, as the paper does).
from colourgym.oracle import make_oracle

person = make_oracle("person")
rng = np.random.default_rng(5)
for i, mask in enumerate(frame.named_masks):
    if mask.any():
        answer = person.ask(scene, i, rng)
        if answer.term is not None:  # not an abstention ("not sure")
            namer.add(frame.image, mask, answer.term)
report = namer.retrain()
print(report)

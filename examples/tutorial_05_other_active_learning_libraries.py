"""
colourgym's pools in scikit-activeml and modAL
==============================================

:func:`colourgym.bench.make_pool` gives a pool of objects as arrays (features, the person's
answers, a held-out set), so any active-learning library can ask the questions. colourgym's
learners are scikit-learn estimators and fit into both.
"""

# %%
# scikit-activeml: margin sampling with a k-NN wrapped as its ``SklearnClassifier``.
# Names are strings, so scikit-activeml's missing label for them is ``None``.
import warnings

import numpy as np
from skactiveml.classifier import SklearnClassifier
from skactiveml.pool import UncertaintySampling

from colourgym.bench import make_pool
from colourgym.learners import make_learner

pool = make_pool("totems", "dusk", "person", n_pool=200, n_test=200, seed=0)
print(pool.X_pool.shape, pool.X_test.shape, pool.metadata["regime"])
clf = SklearnClassifier(make_learner("knn", random_state=0), classes=pool.names,
                        missing_label=None, random_state=0)  # fmt: skip
qs = UncertaintySampling(method="margin_sampling", missing_label=None, random_state=0)
y = pool.unanswered()  # None everywhere: nothing asked yet
# Before the first answer its classifier cannot be fitted, and says so; that is expected.
warnings.filterwarnings("ignore", message="Since the 'base_estimator' could not be fitted")
for _ in range(20):
    (i,) = qs.query(pool.X_pool, y, clf)  # the object to ask about
    y[i] = pool.y_pool[i]  # what the person answers
clf.fit(pool.X_pool, y)
print(f"scikit-activeml, 20 answers: held-out accuracy {clf.score(pool.X_test, pool.y_test):.2f}")

# %%
# modAL: the same pool, margin sampling among the objects not yet asked about.
from modAL.uncertainty import margin_sampling

asked = [0]  # one answer to start from
for _ in range(19):
    model = make_learner("knn").fit(pool.X_pool[asked], pool.y_pool[asked])
    left = np.setdiff1d(np.arange(len(pool.X_pool)), asked)
    (k,), _ = margin_sampling(model, pool.X_pool[left])
    asked.append(int(left[k]))
model = make_learner("knn").fit(pool.X_pool[asked], pool.y_pool[asked])
print(f"modAL, {len(asked)} answers: held-out accuracy {model.score(pool.X_test, pool.y_test):.2f}")

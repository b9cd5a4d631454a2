"""The speed paths that repeat steps of scikit-learn's and scipy's private code, behind one gate.

The active loop refits a learner on a few answers after every question, where scikit-learn's
per-call costs (input checks, cloning, joblib dispatch, scipy's optimiser wrappers) cost more
than the fits. The paths here skip them by repeating what scikit-learn and scipy do inside,
through their private functions and classes, with the same results bit for bit:

- :class:`ParamNamesOnce`: a class's parameter names read once (``BaseEstimator._get_param_names``);
- :func:`answer_arrays_at_once`: scikit-learn's dataframe tests answer numpy arrays at once
  inside :func:`~colourgym.learners.validated_input`;
- :class:`_Forest`: a random forest's trees built in turn (``sklearn.tree._tree``,
  ``sklearn.ensemble._forest``);
- :class:`_MLP`: the perceptron's L-BFGS loss fused and scipy's L-BFGS-B loop driven directly
  (``scipy.optimize._lbfgsb``).

Private code changes between releases without notice, so all of them switch on through one
gate, :func:`fast_paths`: only with the scikit-learn and scipy releases they were checked
against (:data:`TESTED_WITH`), and not when the environment variable ``COLOURGYM_FAST_PATHS``
is ``0``. Off, every fit takes scikit-learn's and scipy's public path: the same results,
slower. The bench's ``manifest.json`` and ``colourgym info`` say whether the gate was open and
why (:func:`fast_paths_status`); the tests check each path against the public one.
"""

from __future__ import annotations

import functools
import os
from math import ceil
from numbers import Integral
from typing import Any, cast

import numpy as np
from scipy.special import xlogy
from sklearn.base import BaseEstimator, clone
from sklearn.ensemble import RandomForestClassifier
from sklearn.neural_network import MLPClassifier
from sklearn.tree import DecisionTreeClassifier

from colourgym.learners._validated import input_validated

#: The releases (major.minor) whose private code the paths repeat, checked by the tests.
TESTED_WITH = {"scikit-learn": "1.9", "scipy": "1.17"}

#: Set to ``0`` to keep every fit on scikit-learn's and scipy's public paths.
ENV_VAR = "COLOURGYM_FAST_PATHS"


def _release(version: str) -> str:
    return ".".join(version.split(".")[:2])


@functools.cache
def fast_paths_status() -> dict:
    """Whether the gate is open, why, and the versions it compared.

    Returns
    -------
    dict
        ``{"enabled": bool, "reason": str, "tested_with": {...}, "installed": {...}}``.
    """
    import scipy
    import sklearn

    installed = {"scikit-learn": sklearn.__version__, "scipy": scipy.__version__}
    off = [
        f"{name} {installed[name]} is not the tested {want}"
        for name, want in TESTED_WITH.items() if _release(installed[name]) != want
    ]  # fmt: skip
    if os.environ.get(ENV_VAR, "").strip() == "0":
        enabled, reason = False, f"{ENV_VAR}=0"
    elif off:
        enabled, reason = False, "; ".join(off)
    else:
        enabled, reason = True, "the installed releases are the tested ones"
    return {"enabled": enabled, "reason": reason, "tested_with": dict(TESTED_WITH),
            "installed": installed}  # fmt: skip


def fast_paths() -> bool:
    """Whether the private-code speed paths are on (read once per process)."""
    return fast_paths_status()["enabled"]


def answer_arrays_at_once() -> None:
    """Inside :func:`validated_input`: scikit-learn's dataframe tests answer a numpy array at once.

    Each of scikit-learn's input checks asks narwhals whether its input is a dataframe or a
    series (``_nw_into_df_or_series``) and for its column names (``_get_feature_names``),
    through about twenty static attribute lookups each time. For an object whose type is
    exactly ``numpy.ndarray`` the answers are "no" and "none" (narwhals knows no ndarray
    frames; checked here on one array before installing). Installed once, these two
    functions of ``sklearn.utils.validation`` give those answers directly inside the
    context and defer to scikit-learn's own for everything else, and everywhere outside it.
    """
    global _ANSWERS_INSTALLED
    if _ANSWERS_INSTALLED or not fast_paths():
        return
    _ANSWERS_INSTALLED = True
    from sklearn.utils import validation

    frame_test = getattr(validation, "_nw_into_df_or_series", None)
    names = getattr(validation, "_get_feature_names", None)
    sample = np.zeros((2, 2))
    if frame_test is None or names is None or frame_test(sample) or names(sample) is not None:
        return

    def nw_into_df_or_series(x):
        if type(x) is np.ndarray and input_validated() and fast_paths():
            return False
        return frame_test(x)

    def get_feature_names(X):
        if type(X) is np.ndarray and input_validated() and fast_paths():
            return None
        return names(X)

    validation._nw_into_df_or_series = nw_into_df_or_series
    validation._get_feature_names = get_feature_names


_ANSWERS_INSTALLED = False


@functools.cache
def _init_parameters(cls: type) -> tuple[str, ...]:
    return tuple(BaseEstimator._get_param_names.__func__(cls))


class ParamNamesOnce:
    """scikit-learn's ``_get_param_names``, read from ``__init__``'s signature once per class.

    ``get_params`` reads the signature each time, twice in every ``clone``; the active loop
    clones a learner after every answer. A class's ``__init__`` does not change, so its names
    are kept. Put this mixin before ``BaseEstimator``.
    """

    @classmethod
    def _get_param_names(cls) -> list[str]:
        if not fast_paths():
            return cast("Any", super())._get_param_names()  # BaseEstimator's, after this mixin
        klass: type = cls
        return list(_init_parameters(klass))


def _lbfgsb(fun_and_grad, x0, *, maxfun, maxiter, gtol, maxcor=10, ftol=2.2204460492503131e-09,
            maxls=20):  # fmt: skip
    """``scipy.optimize.minimize(fun_and_grad, x0, method="L-BFGS-B", jac=True)``, unbounded.

    The loop of scipy's ``_minimize_lbfgsb`` around the same Fortran routine (``setulb``),
    with the same arguments, evaluations (one at ``x0`` first, none repeated at the same
    point) and stopping rules, without its function wrappers: the same iterates, bit for bit.

    Returns
    -------
    tuple
        ``(x, f, nit, status, message)`` as in the ``OptimizeResult``.
    """
    from scipy.optimize import _lbfgsb
    from scipy.optimize._lbfgsb_py import status_messages, task_messages

    def evaluate(x):  # x is the loop's own copy of the point: not changed after
        f, g = fun_and_grad(x)
        return f, np.atleast_1d(g)

    (n,) = x0.shape
    m, pgtol, factr = maxcor, gtol, ftol / np.finfo(float).eps
    at = np.array(x0, dtype=np.float64)  # the point last evaluated
    f_at, g_at = evaluate(at)
    nfev = 1
    nbd = np.zeros(n, np.int32)
    low_bnd = np.zeros(n, np.float64)
    upper_bnd = np.zeros(n, np.float64)
    x = np.array(x0, dtype=np.float64)
    f = np.array(0.0, dtype=np.float64)
    g = np.zeros((n,), dtype=np.float64)
    wa = np.zeros(2 * m * n + 5 * n + 11 * m * m + 8 * m, np.float64)
    iwa = np.zeros(3 * n, dtype=np.int32)
    task = np.zeros(2, dtype=np.int32)
    ln_task = np.zeros(2, dtype=np.int32)
    lsave = np.zeros(4, dtype=np.int32)
    isave = np.zeros(44, dtype=np.int32)
    dsave = np.zeros(29, dtype=np.float64)
    n_iterations = 0
    while True:
        g = g.astype(np.float64)
        _lbfgsb.setulb(m, x, low_bnd, upper_bnd, nbd, f, g, factr, pgtol, wa, iwa, task,
                       lsave, isave, dsave, maxls, ln_task)  # fmt: skip
        if task[0] == 3:
            if not (x == at).all():  # np.array_equal on arrays of one shape
                at = x.astype(np.float64)
                f_at, g_at = evaluate(at)
                nfev += 1
            f, g = f_at, g_at
        elif task[0] == 1:
            n_iterations += 1
            if n_iterations >= maxiter:
                task[0], task[1] = 5, 504
            elif nfev > maxfun:
                task[0], task[1] = 5, 502
        else:
            break
    if task[0] == 4:
        status = 0
    elif nfev > maxfun or n_iterations >= maxiter:
        status = 1
    else:
        status = 2
    return x, f, n_iterations, status, status_messages[task[0]] + ": " + task_messages[task[1]]


class _TreeGrower:
    """A forest's bootstrap trees grown as ``_parallel_build_trees`` and ``tree._fit`` grow them.

    For trees of a classification forest without class weights, leaf limits, monotonic
    constraints or pruning, on the forest's checked ``X`` (float32) and encoded ``y``
    (``(n, 1)`` float64): the bootstrap counts from the tree's seed, the encoding of ``y``
    (found once: every tree sees the same ``y``), then the same criterion, splitter and
    depth-first builder, built with the same arguments. The same trees, without each tree's
    checks of its input.

    scikit-learn makes two generators of each tree's seed (for its bootstrap and for its
    splitter); making one costs about 60 times as much as seeding one, so the grower keeps
    one and seeds it before each use: the same draws.
    """

    def __init__(self, X, y, missing) -> None:
        classes, codes = np.unique(y[:, 0], return_inverse=True)
        self.X, self.missing = X, missing
        self.classes = classes
        self.n_classes = np.array([classes.shape[0]], dtype=np.intp)
        self.y = np.ascontiguousarray(codes.reshape(-1, 1), dtype=np.float64)
        self.generator = np.random.RandomState()

    def _seeded(self, seed) -> np.random.RandomState:
        """The grower's generator in the state of ``check_random_state(seed)``."""
        if not isinstance(seed, Integral):  # None or a generator: scikit-learn's own rule
            from sklearn.utils import check_random_state

            return check_random_state(seed)
        self.generator.seed(cast("int", seed))  # an int, as a forest draws its trees' seeds
        return self.generator

    def __call__(self, tree, n_bootstrap: int) -> None:
        from sklearn.ensemble._forest import _generate_sample_indices
        from sklearn.tree._classes import CRITERIA_CLF, DENSE_SPLITTERS
        from sklearn.tree._tree import DepthFirstTreeBuilder, Tree

        X, n_samples = self.X, self.X.shape[0]
        indices = _generate_sample_indices(
            self._seeded(tree.random_state), n_samples, n_bootstrap, None
        )
        sample_weight = np.bincount(indices, minlength=n_samples).astype(np.float64)
        random_state = self._seeded(tree.random_state)  # the splitter draws from it in build
        tree.n_features_in_ = n_features = X.shape[1]
        tree.n_outputs_ = 1
        if isinstance(tree.min_samples_leaf, Integral):
            min_samples_leaf = cast("int", tree.min_samples_leaf)
        else:
            min_samples_leaf = ceil(tree.min_samples_leaf * n_samples)
        if isinstance(tree.min_samples_split, Integral):
            min_samples_split = cast("int", tree.min_samples_split)
        else:
            min_samples_split = max(2, ceil(tree.min_samples_split * n_samples))
        min_samples_split = max(min_samples_split, 2 * min_samples_leaf)
        if tree.max_features == "sqrt":
            max_features = max(1, int(np.sqrt(n_features)))
        elif tree.max_features == "log2":
            max_features = max(1, int(np.log2(n_features)))
        elif tree.max_features is None:
            max_features = n_features
        elif isinstance(tree.max_features, Integral):
            max_features = cast("int", tree.max_features)
        elif tree.max_features > 0.0:
            max_features = max(1, int(tree.max_features * n_features))
        else:
            max_features = 0
        tree.max_features_ = max_features
        max_depth = np.iinfo(np.int32).max if tree.max_depth is None else tree.max_depth
        min_weight_leaf = tree.min_weight_fraction_leaf * np.sum(sample_weight)
        n_classes = self.n_classes.copy()
        criterion = CRITERIA_CLF[tree.criterion](1, n_classes)
        splitter = DENSE_SPLITTERS[tree.splitter](
            criterion, max_features, min_samples_leaf, min_weight_leaf, random_state, None
        )
        tree.tree_ = Tree(n_features, n_classes, 1)
        DepthFirstTreeBuilder(
            splitter, min_samples_split, min_samples_leaf, min_weight_leaf, max_depth,
            tree.min_impurity_decrease,
        ).build(tree.tree_, X, self.y, sample_weight, self.missing)  # fmt: skip
        tree.n_classes_ = n_classes[0]
        tree.classes_ = self.classes.copy()


class _Forest(ParamNamesOnce, RandomForestClassifier):
    """``RandomForestClassifier`` whose trees, inside ``validated_input``, are built directly.

    scikit-learn makes each tree by cloning its template and setting the forest's tree
    parameters, then its ``random_state`` (one draw from the forest's generator); on a few
    answers that costs about as much as growing the tree. Here the template's parameters are
    read once per fit and each tree is constructed with them and the same draw, in the same
    order: the same trees.
    """

    def fit(self, X, y, sample_weight=None):
        """Fit as ``RandomForestClassifier.fit``."""
        self._tree_params = None
        try:
            if input_validated() and fast_paths() and self._plain_fit(sample_weight):
                return self._fit_in_turn(X, y)
            return super().fit(X, y, sample_weight)
        finally:
            del self._tree_params

    def _plain_fit(self, sample_weight) -> bool:
        return (
            sample_weight is None and self.bootstrap is True and self.max_samples is None
            and self.oob_score is False and self.warm_start is False
            and self.class_weight is None and type(self.estimator) is DecisionTreeClassifier
        )  # fmt: skip

    def _plain_trees(self) -> bool:
        from sklearn.tree._classes import CRITERIA_CLF

        return (
            isinstance(self.criterion, str) and self.criterion in CRITERIA_CLF
            and self.max_leaf_nodes is None and self.monotonic_cst is None
            and self.ccp_alpha == 0.0 and self.estimator.splitter == "best"
        )  # fmt: skip

    def _fit_in_turn(self, X, y):
        """``RandomForestClassifier.fit`` without sample weights, its trees built in turn.

        The steps of scikit-learn's fit for a bootstrap forest without class or sample
        weights, out-of-bag score or warm start, with each tree built in this thread by
        scikit-learn's own ``_parallel_build_trees`` rather than dispatched through joblib.
        """
        from sklearn.ensemble._forest import _get_n_samples_bootstrap, _parallel_build_trees
        from sklearn.utils import check_random_state
        from sklearn.utils.validation import validate_data

        X, y = validate_data(
            self, X, y, multi_output=True, accept_sparse="csc", dtype=np.float32,
            ensure_all_finite=False,
        )  # fmt: skip
        missing = type(self.estimator)(
            criterion=self.criterion
        )._compute_missing_values_in_feature_mask(X, estimator_name=type(self).__name__)
        y = np.atleast_1d(y)
        if y.ndim == 1:
            y = np.reshape(y, (-1, 1))
        self._n_samples, self.n_outputs_ = y.shape
        y, self._sample_weight = self._validate_y_class_weight(y, None)
        if getattr(y, "dtype", None) != np.float64 or not y.flags.contiguous:
            y = np.ascontiguousarray(y, dtype=np.float64)
        n_bootstrap = _get_n_samples_bootstrap(X.shape[0], self.max_samples, None)
        self._n_samples_bootstrap = n_bootstrap
        self._validate_estimator()
        random_state = check_random_state(self.random_state)
        trees = [
            self._make_estimator(append=False, random_state=random_state)
            for _ in range(self.n_estimators)
        ]
        if self._plain_trees():
            grow = _TreeGrower(X, y, missing)
            for tree in trees:
                grow(tree, n_bootstrap)
            self.estimators_ = trees
        else:
            self.estimators_ = [
                _parallel_build_trees(
                    tree,
                    True,
                    X,
                    y,
                    None,
                    i,
                    len(trees),
                    verbose=self.verbose,
                    class_weight=None,
                    n_samples_bootstrap=n_bootstrap,
                    missing_values_in_feature_mask=missing,
                )
                for i, tree in enumerate(trees)
            ]
        if self.n_outputs_ == 1:
            self.n_classes_ = self.n_classes_[0]
            self.classes_ = self.classes_[0]
        return self

    def _make_estimator(self, append=True, random_state=None):
        if not (
            input_validated() and fast_paths()
            and type(self.estimator_) is DecisionTreeClassifier
            and random_state is not None and not append
            and getattr(self, "_tree_params", False) is not False
        ):  # fmt: skip
            return super()._make_estimator(append=append, random_state=random_state)
        if self._tree_params is None:
            template = clone(self.estimator_)
            template.set_params(**{p: getattr(self, p) for p in self.estimator_params})
            self._tree_params = template.get_params(deep=False)
        tree = DecisionTreeClassifier(**self._tree_params)
        # what _set_random_states draws: a tree's one random_state parameter
        tree.random_state = random_state.randint(np.iinfo(np.int32).max)
        return tree


#: Machine epsilon by dtype, for the loss's clip.
_EPS = {np.dtype(t): np.finfo(t).eps for t in (np.float64, np.float32)}


class _MLP(ParamNamesOnce, MLPClassifier):
    """``MLPClassifier`` whose L-BFGS loss and gradient, inside ``validated_input``, are fused.

    The same operations as ``MLPClassifier._loss_grad_lbfgs`` (unpack, forward pass, log loss
    with the L2 term, backpropagation, pack) in the same order, for ReLU hidden layers and no
    sample weights, without its layers of calls: the solver's iterations are the same, bit for
    bit. Anything else goes through scikit-learn's own.
    """

    def _fit_lbfgs(self, *args, **kwargs):
        # scikit-learn's own call, whatever its release's arguments, unless the gate is open
        if not (input_validated() and fast_paths()):
            return super()._fit_lbfgs(*args, **kwargs)
        X, y, sample_weight, activations, deltas, coef_grads, intercept_grads, layer_units = args
        from scipy.optimize import OptimizeResult
        from sklearn.neural_network._multilayer_perceptron import _pack
        from sklearn.utils.optimize import _check_optimize_result

        # MLPClassifier._fit_lbfgs, with scipy's L-BFGS-B driven directly (_lbfgsb)
        self._coef_indptr, self._intercept_indptr, start = [], [], 0
        for i in range(self.n_layers_ - 1):
            n_fan_in, n_fan_out = layer_units[i], layer_units[i + 1]
            end = start + n_fan_in * n_fan_out
            self._coef_indptr.append((start, end, (n_fan_in, n_fan_out)))
            start = end
        for i in range(self.n_layers_ - 1):
            end = start + layer_units[i + 1]
            self._intercept_indptr.append((start, end))
            start = end
        args = (X, y, sample_weight, activations, deltas, coef_grads, intercept_grads)
        x, f, nit, status, message = _lbfgsb(
            lambda w: self._loss_grad_lbfgs(w, *args), _pack(self.coefs_, self.intercepts_),
            maxfun=self.max_fun, maxiter=self.max_iter, gtol=self.tol,
        )  # fmt: skip
        result = OptimizeResult(status=status, message=message, nit=nit)
        self.n_iter_ = _check_optimize_result("lbfgs", result, self.max_iter)
        self.loss_ = f
        self._unpack(x)

    def _loss_grad_lbfgs(self, packed_coef_inter, *args):
        if not (input_validated() and fast_paths()):  # scikit-learn's own, with its arguments
            return super()._loss_grad_lbfgs(packed_coef_inter, *args)
        X, y, sample_weight, activations, deltas, coef_grads, intercept_grads = args
        if not (
            sample_weight is None and self.activation == "relu" and self.loss == "log_loss"
            and type(X) is np.ndarray
        ):  # fmt: skip
            return super()._loss_grad_lbfgs(packed_coef_inter, *args)
        coefs, intercepts, n_layers = self.coefs_, self.intercepts_, self.n_layers_ - 1
        for i in range(n_layers):  # _unpack
            start, end, shape = self._coef_indptr[i]
            coefs[i] = packed_coef_inter[start:end].reshape(shape)
            start, end = self._intercept_indptr[i]
            intercepts[i] = packed_coef_inter[start:end]
        for i in range(n_layers):  # _forward_pass
            z = activations[i] @ coefs[i]
            z += intercepts[i]
            if i + 1 != n_layers:
                np.maximum(z, 0, out=z)  # inplace_relu
            activations[i + 1] = z
        out, n = activations[-1], X.shape[0]
        if self.out_activation_ == "softmax" and out.shape[1] > 1 and y.shape[1] > 1:
            # inplace_softmax and log_loss, each reduction the ufunc's that np.max, np.sum
            # and np.average call (np.average without weights divides the sum by n)
            tmp = out - np.maximum.reduce(out, axis=1)[:, np.newaxis]
            np.exp(tmp, out=out)
            out /= np.add.reduce(out, axis=1)[:, np.newaxis]
            # np.clip's value, as maximum then minimum (each passes nan on as clip does)
            eps = _EPS[out.dtype] if out.dtype in _EPS else np.finfo(out.dtype).eps
            clipped = np.minimum(np.maximum(out, eps), 1 - eps)
            loss = -np.add.reduce(np.add.reduce(xlogy(y, clipped), axis=0) / n)
        else:
            from sklearn.neural_network._base import ACTIVATIONS, LOSS_FUNCTIONS

            ACTIVATIONS[self.out_activation_](out)
            loss_name = "binary_log_loss" if self.out_activation_ == "logistic" else "log_loss"
            loss = LOSS_FUNCTIONS[loss_name](y, out, None)
        values = 0
        for s in coefs:
            s = s.ravel()
            values += np.dot(s, s)
        sw_sum = n
        loss += (0.5 * self.alpha) * values / sw_sum
        last = n_layers - 1
        deltas[last] = out - y
        for i in range(last, -1, -1):  # _compute_loss_grad, then the layer below
            g = activations[i].T @ deltas[i]
            g += self.alpha * coefs[i]
            g /= sw_sum
            coef_grads[i] = g
            intercept_grads[i] = np.add.reduce(deltas[i], axis=0) / sw_sum  # np.sum
            if i > 0:
                d = deltas[i] @ coefs[i].T
                d[activations[i] == 0] = 0  # inplace_relu_derivative
                deltas[i - 1] = d
        grad = np.concatenate([a.ravel() for a in coef_grads + intercept_grads])  # _pack
        return loss, grad

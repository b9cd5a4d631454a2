"""Baseline learners that wrap scikit-learn classifiers for the active loop."""

from __future__ import annotations

import functools
import warnings
from math import ceil
from numbers import Integral

import numpy as np
from scipy.special import xlogy
from sklearn.base import clone
from sklearn.ensemble import RandomForestClassifier
from sklearn.exceptions import ConvergenceWarning
from sklearn.naive_bayes import GaussianNB
from sklearn.neighbors import NearestCentroid
from sklearn.neural_network import MLPClassifier
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import PolynomialFeatures, StandardScaler
from sklearn.svm import SVC
from sklearn.tree import DecisionTreeClassifier
from sklearn.utils.validation import check_is_fitted

from colourgym.learners._base import (
    ParamNamesOnce,
    WrappedClassifier,
    call_estimator,
    check_fit_input,
    check_predict_input,
    input_validated,
    softmax,
)


class NearestCentroidClassifier(WrappedClassifier):
    """Nearest class mean, Euclidean (scikit-learn's ``NearestCentroid``).

    Probabilities are ``softmax(-d^2 / (2 s^2))`` over the squared distances ``d^2`` to the
    centroids, with ``s^2`` the pooled within-class variance per feature (the overall
    variance while every class has one sample, 1 if that is zero too), so the most probable
    class is the nearest centroid. scikit-learn's own ``predict_proba`` divides by the
    within-class variance and is undefined while every class has one sample.

    Parameters
    ----------
    shrink_threshold
        Shrinks the centroids towards the overall mean (nearest shrunken centroids);
        ``None`` keeps the plain means.
    random_state
        Accepted so that every learner takes one; the fit draws nothing.
    """

    _draws_random = False  # see colourgym.learners.draws_random

    def __init__(self, *, shrink_threshold: float | None = None, random_state=None) -> None:
        self.shrink_threshold = shrink_threshold
        self.random_state = random_state

    def _build(self, X, y):
        return NearestCentroid(shrink_threshold=self.shrink_threshold)

    def fit(self, X, y):
        """Fit the centroids and the spread used for probabilities.

        Parameters
        ----------
        X : array-like of shape (n_samples, n_features)
            Features.
        y : array-like of shape (n_samples,)
            Class labels.

        Returns
        -------
        self
            The fitted learner.
        """
        Xv, yv = check_fit_input(self, X, y)
        if np.all(Xv == Xv[0]) and len(np.unique(yv)) > 1:
            # scikit-learn refuses data without variance; every centroid is that one point.
            self.classes_ = np.unique(yv)
            self.estimator_ = None
            self.centroids_ = np.repeat(Xv[:1], len(self.classes_), axis=0)
            self.spread_ = 1.0
            return self
        super().fit(X, y)
        if self.estimator_ is None:
            self.centroids_ = Xv[:1].copy()
            self.spread_ = 1.0
            return self
        self.centroids_ = self.estimator_.centroids_
        dev = Xv - self.centroids_[np.searchsorted(self.classes_, yv)]
        var = float((dev**2).mean())
        if var <= 0:
            var = float(Xv.var(axis=0).mean())
        self.spread_ = var if var > 0 else 1.0
        return self

    def predict_proba(self, X):
        """Softmax of minus the scaled squared distances to the centroids.

        Parameters
        ----------
        X : array-like of shape (n_samples, n_features)
            Features.

        Returns
        -------
        numpy.ndarray
            ``(n_samples, n_classes)``; rows sum to 1.
        """
        check_is_fitted(self)
        X = check_predict_input(self, X)
        d2 = ((X[:, None, :] - self.centroids_[None]) ** 2).sum(-1)
        return softmax(-d2 / (2 * self.spread_))


class GaussianNBClassifier(WrappedClassifier):
    """Gaussian naive Bayes (scikit-learn's ``GaussianNB``).

    scikit-learn adds ``var_smoothing`` times the largest feature variance to every variance;
    when all samples are equal (one answer per class at the start of a run) that is zero and
    the likelihoods are undefined, so the variances are also floored at ``var_smoothing``.

    Parameters
    ----------
    var_smoothing
        Share of the largest feature variance added to all variances, and their floor.
    random_state
        Accepted so that every learner takes one; the fit draws nothing.
    """

    _draws_random = False  # see colourgym.learners.draws_random

    def __init__(self, *, var_smoothing: float = 1e-9, random_state=None) -> None:
        self.var_smoothing = var_smoothing
        self.random_state = random_state

    def _check_params(self):
        if not self.var_smoothing > 0:
            raise ValueError(f"var_smoothing must be > 0, got {self.var_smoothing!r}")

    def _build(self, X, y):
        return GaussianNB(var_smoothing=self.var_smoothing)

    def fit(self, X, y):
        """Fit the per-class Gaussians; see :meth:`WrappedClassifier.fit`."""
        super().fit(X, y)
        if self.estimator_ is not None:
            self.estimator_.var_ = np.maximum(self.estimator_.var_, self.var_smoothing)
        return self

    def _proba(self, X):
        # Renormalise: far from tiny variances the log-likelihoods reach 1e13 and scikit-learn's
        # log-sum-exp leaves rows summing to 1 only to about 1e-3.
        p = self.estimator_.predict_proba(X)
        return p / p.sum(axis=1, keepdims=True)


class LogisticRegressionClassifier(WrappedClassifier):
    """Multinomial logistic regression on standardised features (optionally quadratic).

    Parameters
    ----------
    C
        Inverse strength of the L2 penalty.
    degree
        1 for linear features; 2 adds the squares and products of the features.
    max_iter
        Iterations of the solver.
    random_state
        Accepted so that every learner takes one; the fit draws nothing.
    """

    _draws_random = False  # see colourgym.learners.draws_random

    def __init__(
        self, *, C: float = 1.0, degree: int = 1, max_iter: int = 1000, random_state=None
    ) -> None:
        self.C = C
        self.degree = degree
        self.max_iter = max_iter
        self.random_state = random_state

    def _check_params(self):
        if self.degree not in (1, 2):
            raise ValueError(f"degree must be 1 or 2, got {self.degree!r}")

    def _build(self, X, y):
        from sklearn.linear_model import LogisticRegression

        steps = [StandardScaler()]
        if self.degree == 2:
            steps += [PolynomialFeatures(2, include_bias=False), StandardScaler()]
        return make_pipeline(*steps, LogisticRegression(C=self.C, max_iter=self.max_iter))

    def fit(self, X, y):
        """Fit the regression; see :meth:`WrappedClassifier.fit`."""
        super().fit(X, y)
        self.n_iter_ = 0 if self.estimator_ is None else int(np.max(self.estimator_[-1].n_iter_))
        return self


class RBFSVMClassifier(WrappedClassifier):
    """Support vector machine with an RBF kernel on standardised features.

    Probabilities are a softmax of the one-vs-rest decision values times ``temperature``
    (a sigmoid for two classes), which keeps the class ranking of the SVM itself. Platt
    scaling (scikit-learn's deprecated ``probability=True``) runs an internal 5-fold
    cross-validation that a handful of answers cannot support.

    Parameters
    ----------
    C
        Penalty of the margin violations.
    gamma
        Kernel coefficient, as in ``sklearn.svm.SVC``.
    temperature
        Scale of the decision values before the softmax.
    random_state
        Accepted so that every learner takes one; the fit draws nothing.
    """

    _draws_random = False  # see colourgym.learners.draws_random

    def __init__(
        self, *, C: float = 1.0, gamma: str | float = "scale", temperature=2.0, random_state=None
    ):
        self.C = C
        self.gamma = gamma
        self.temperature = temperature
        self.random_state = random_state

    def _build(self, X, y):
        return make_pipeline(
            StandardScaler(), SVC(C=self.C, gamma=self.gamma, decision_function_shape="ovr")
        )

    def decision_function(self, X):
        """Decision values of the SVM, ``(n,)`` for two classes, else ``(n, n_classes)``.

        Parameters
        ----------
        X : array-like of shape (n_samples, n_features)
            Features.

        Returns
        -------
        numpy.ndarray
            Higher is more the (second) class.
        """
        check_is_fitted(self)
        X = check_predict_input(self, X)
        if self.estimator_ is None:
            return np.zeros(len(X))
        return call_estimator(self.estimator_, "decision_function", X)

    def _proba(self, X):
        d = call_estimator(self.estimator_, "decision_function", X) * self.temperature
        if d.ndim == 1:
            d = np.column_stack([-d / 2, d / 2])
        return softmax(d)


@functools.cache
def _lbfgsb_driver_checked() -> bool:
    """Whether :func:`_lbfgsb` is scipy's own L-BFGS-B loop (checked against scipy 1.17)."""
    import scipy

    return scipy.__version__.split(".")[:2] == ["1", "17"]


@functools.cache
def _sklearn_checked() -> bool:
    """Whether ``_Forest`` and ``_MLP`` follow this scikit-learn's fits (checked against 1.9).

    Their fast paths repeat steps of scikit-learn's private code; with another version every
    fit takes scikit-learn's own path.
    """
    import sklearn

    return sklearn.__version__.split(".")[:2] == ["1", "9"]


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
        self.generator.seed(seed)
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
            min_samples_leaf = tree.min_samples_leaf
        else:
            min_samples_leaf = ceil(tree.min_samples_leaf * n_samples)
        if isinstance(tree.min_samples_split, Integral):
            min_samples_split = tree.min_samples_split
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
            max_features = tree.max_features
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
            if input_validated() and _sklearn_checked() and self._plain_fit(sample_weight):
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
            input_validated() and _sklearn_checked()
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

    def _fit_lbfgs(
        self, X, y, sample_weight, activations, deltas, coef_grads, intercept_grads,
        layer_units,
    ):  # fmt: skip
        if not (input_validated() and _sklearn_checked() and _lbfgsb_driver_checked()):
            return super()._fit_lbfgs(
                X, y, sample_weight, activations, deltas, coef_grads, intercept_grads,
                layer_units,
            )  # fmt: skip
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

    def _loss_grad_lbfgs(
        self, packed_coef_inter, X, y, sample_weight, activations, deltas, coef_grads,
        intercept_grads,
    ):  # fmt: skip
        if not (
            input_validated() and _sklearn_checked() and sample_weight is None
            and self.activation == "relu"
            and self.loss == "log_loss" and type(X) is np.ndarray
        ):  # fmt: skip
            return super()._loss_grad_lbfgs(
                packed_coef_inter, X, y, sample_weight, activations, deltas, coef_grads,
                intercept_grads,
            )  # fmt: skip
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


class RandomForestLearner(WrappedClassifier):
    """Random forest (scikit-learn's ``RandomForestClassifier``).

    Parameters
    ----------
    n_estimators
        Number of trees.
    max_depth
        Depth limit of each tree; ``None`` grows them fully.
    random_state
        Seed of the bootstrap and feature draws.
    """

    def __init__(self, *, n_estimators: int = 100, max_depth: int | None = None, random_state=None):
        self.n_estimators = n_estimators
        self.max_depth = max_depth
        self.random_state = random_state

    #: Its probabilities are the forest's ``predict_proba`` (what ONNX export converts).
    proba_is_estimators = True

    def _build(self, X, y):
        return _Forest(
            n_estimators=self.n_estimators, max_depth=self.max_depth,
            random_state=self.random_state,
        )  # fmt: skip

    def _proba(self, X):
        if not input_validated():
            return self.estimator_.predict_proba(X)
        # The forest's predict_proba on one core: each tree's on float32 features, summed
        # in order and averaged, without the joblib round and the checks of each tree.
        forest = self.estimator_
        X32 = np.asarray(X, dtype=np.float32)
        proba = np.zeros((len(X32), forest.n_classes_))
        for tree in forest.estimators_:
            proba += tree.predict_proba(X32, check_input=False)
        proba /= len(forest.estimators_)
        return proba


class MLPLearner(WrappedClassifier):
    """A small multi-layer perceptron on standardised features (scikit-learn's ``MLPClassifier``).

    The solver's convergence warnings are silenced: the loop refits on a few answers after
    every question, where ``max_iter`` is a budget rather than a promise.

    Parameters
    ----------
    hidden_layer_sizes
        Units per hidden layer.
    alpha
        L2 penalty.
    max_iter
        Iterations of the solver.
    random_state
        Seed of the initial weights.

    Attributes
    ----------
    n_iter_ : int
        Solver iterations of the last fit (0 while one class is known).
    """

    def __init__(
        self, *, hidden_layer_sizes=(32,), alpha: float = 1e-3, max_iter: int = 500,
        random_state=None,
    ) -> None:  # fmt: skip
        self.hidden_layer_sizes = hidden_layer_sizes
        self.alpha = alpha
        self.max_iter = max_iter
        self.random_state = random_state

    def _build(self, X, y):
        return make_pipeline(
            StandardScaler(),
            _MLP(
                hidden_layer_sizes=self.hidden_layer_sizes, alpha=self.alpha,
                max_iter=self.max_iter, solver="lbfgs", random_state=self.random_state,
            ),
        )  # fmt: skip

    def fit(self, X, y):
        """Fit the network; see :meth:`WrappedClassifier.fit`."""
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ConvergenceWarning)
            super().fit(X, y)
        self.n_iter_ = 0 if self.estimator_ is None else int(self.estimator_[-1].n_iter_)
        return self

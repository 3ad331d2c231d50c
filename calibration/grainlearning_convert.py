#!/usr/bin/env python3
"""Converts GrainLearning's pickled files into plain files granwave reads natively (needs only
Debian's python3-numpy; the pickles' scikit-learn classes are replaced by plain stand-ins, so
scikit-learn need not be installed). GrainLearning: github.com/GrainLearning/grainLearning.

  grainlearning_convert.py runs OUT.npy OBS[,OBS...] PARAMS_OUT.txt PARAM[,PARAM...] RUN.npy...
      Per-run dictionaries (np.save of a dict: {param: float, obs: array over the control points})
      → OUT.npy, one float64 array runs × observables × points (GrainLearning's sim_data
      layout), in the order the run files are given, and PARAMS_OUT.txt, a table `# names` with
      each run's own parameter values (17 digits), so that granwave can check that table row i
      belongs to run i.
  grainlearning_convert.py posterior POSTERIOR.npy OUT.txt
      GrainLearning's posterior.npy (resampled parameters, σ, covariance matrix, posterior of
      every sample at every control point) → `sigma <σ>` then `# weight` and the posterior at the
      last control point, one sample per line (17 digits).
  grainlearning_convert.py gmm GMM.pkl OUT.txt PARAM[,PARAM...]
      A pickled proposal (max_params, BayesianGaussianMixture) → granwave's mixture text:
      `parameters`, `offset`, `scale` (u = (θ − offset)/scale, θ in the table's units; the
      pickles of GrainLearning ≤ 1.x normalise by the maximum only: offset 0, scale = max_params),
      then per component `weight`, `mean`, `covariance` (full, row-major).
Writes each output to a temporary name, then renames it (nothing half-written). Exit 2 on bad
input, with one line naming the file.
"""
import os
import pickle
import sys

import numpy as np


def fail(message):
    print(f"grainlearning_convert: {message}", file=sys.stderr)
    sys.exit(2)


def write_atomically(path, write):
    temporary = path + ".tmp"
    write(temporary)
    os.replace(temporary, path)


class _Stand_in:
    """Any scikit-learn object: its pickled state becomes its attributes."""

    def __init__(self, *args, **kwargs):
        pass

    def __setstate__(self, state):
        if isinstance(state, dict):
            self.__dict__.update(state)


class _Unpickler(pickle.Unpickler):
    def find_class(self, module, name):
        if module.split(".")[0] == "sklearn":
            return type(name, (_Stand_in,), {})
        if module.split(".")[0] not in ("numpy", "builtins", "copyreg", "collections"):
            raise pickle.UnpicklingError(f"refusing to load {module}.{name}")
        return super().find_class(module, name)


def load_pickled_npy(path):
    try:
        with open(path, "rb") as f:
            version = np.lib.format.read_magic(f)
            shape, fortran, dtype = np.lib.format._read_array_header(f, version)
            if dtype != object:
                return np.lib.format.read_array(open(path, "rb"))
            return _Unpickler(f).load()
    except (OSError, ValueError, pickle.UnpicklingError, EOFError) as e:
        fail(f"{path}: cannot be read ({e})")


def runs(args):
    if len(args) < 5:
        fail("runs: expected OUT.npy OBS[,OBS...] PARAMS_OUT.txt PARAM[,PARAM...] RUN.npy...")
    out, observables, params_out, parameters, files = args[0], args[1].split(","), args[2], args[3].split(","), args[4:]
    sims, values = [], []
    for path in files:
        d = load_pickled_npy(path)
        d = d.item() if isinstance(d, np.ndarray) and d.dtype == object and d.shape == () else d
        if not isinstance(d, dict):
            fail(f"{path}: not a pickled dictionary")
        for key in observables + parameters:
            if key not in d:
                fail(f"{path}: no key '{key}' (keys: {', '.join(map(str, d))})")
        rows = [np.asarray(d[key], dtype=float).ravel() for key in observables]
        if len({len(r) for r in rows} | ({len(sims[0][0])} if sims else set())) != 1:
            fail(f"{path}: observables of different lengths")
        sims.append(rows)
        values.append([float(np.asarray(d[key]).ravel()[0]) for key in parameters])
    write_atomically(out, lambda t: np.save(open(t, "wb"), np.array(sims, dtype="<f8")))

    def table(t):
        with open(t, "w") as f:
            f.write("# " + " ".join(parameters) + "\n")
            for v in values:
                f.write(" ".join(f"{x:.17g}" for x in v) + "\n")

    write_atomically(params_out, table)


def posterior(args):
    if len(args) != 2:
        fail("posterior: expected POSTERIOR.npy OUT.txt")
    p = load_pickled_npy(args[0])
    if not (isinstance(p, np.ndarray) and p.dtype == object and p.shape == (4,)):
        fail(f"{args[0]}: expected GrainLearning's 4-tuple (resampled, sigma, cov, posterior)")
    weights = np.asarray(p[3], dtype=float)[:, -1]

    def write(t):
        with open(t, "w") as f:
            f.write(f"sigma {float(p[1]):.17g}\n# weight\n")
            for w in weights:
                f.write(f"{w:.17g}\n")

    write_atomically(args[1], write)


def gmm(args):
    if len(args) != 3:
        fail("gmm: expected GMM.pkl OUT.txt PARAM[,PARAM...]")
    try:
        with open(args[0], "rb") as f:
            loaded = _Unpickler(f).load()
    except (OSError, pickle.UnpicklingError, EOFError) as e:
        fail(f"{args[0]}: cannot be read ({e})")
    if not (isinstance(loaded, tuple) and len(loaded) == 2):
        fail(f"{args[0]}: expected (max_params, mixture)")
    scale, mixture = np.asarray(loaded[0], dtype=float), loaded[1]
    names = args[2].split(",")
    if len(names) != len(scale):
        fail(f"{args[0]}: {len(scale)} parameters, {len(names)} names given")
    kind = getattr(mixture, "covariance_type", "full")
    weights, means, cov = mixture.weights_, np.asarray(mixture.means_), np.asarray(mixture.covariances_)
    k, d = means.shape
    full = {"full": lambda: cov, "tied": lambda: np.repeat(cov[None], k, 0),
            "diag": lambda: np.array([np.diag(c) for c in cov]),
            "spherical": lambda: np.array([c * np.eye(d) for c in cov])}[kind]()

    def write(t):
        with open(t, "w") as f:
            f.write(f"# Gaussian mixture converted from {os.path.basename(args[0])}: u = (theta - offset) / scale\n")
            f.write("parameters " + " ".join(names) + "\n")
            f.write("offset " + " ".join("0" for _ in names) + "\n")
            f.write("scale " + " ".join(f"{v:.17g}" for v in scale) + "\n")
            f.write(f"components {k}\n")
            for c in range(k):
                f.write(f"weight {weights[c]:.17g}\n")
                f.write("mean " + " ".join(f"{v:.17g}" for v in means[c]) + "\n")
                f.write("covariance " + " ".join(f"{v:.17g}" for v in full[c].ravel()) + "\n")

    write_atomically(args[1], write)


def main():
    commands = {"runs": runs, "posterior": posterior, "gmm": gmm}
    if len(sys.argv) < 2 or sys.argv[1] not in commands:
        fail("expected a command: runs, posterior or gmm (see the file's docstring)")
    commands[sys.argv[1]](sys.argv[2:])


if __name__ == "__main__":
    main()

"""Agreement with spatstat: ppm(X ~ 1, Strauss(r)), profilepl, kppm(X ~ 1, "MatClust"/"Thomas"),
Kest(correction = "iso"), mad.test and dclf.test on the same patterns.

Skipped when R with spatstat is missing, except in CI (``CI=true``), where it must run."""

from __future__ import annotations

import os
import shutil
import subprocess
import warnings

import numpy as np
import pandas as pd
import pytest

from oopgis.processes import MaternCluster, Strauss
from oopgis.processes import fit as F
from oopgis.processes.fit import _quadrature as FQ
from oopgis.window import Window

pytestmark = pytest.mark.statistical

W = Window.rectangle(10, 10, 90, 90)
GRID = np.linspace(1.0, 12.0, 23)

R_SCRIPT = r"""
suppressMessages(library(spatstat))
args <- commandArgs(TRUE)
W <- owin(c(10, 90), c(10, 90))
grid <- as.numeric(strsplit(args[2], ",")[[1]])
files <- list.files(args[1], pattern = "^p[0-9]+[.]csv$", full.names = TRUE)
for (f in files) {
  d <- read.csv(f); X <- ppp(d$x, d$y, window = W)
  id <- sub("[.]csv$", "", basename(f))
  fit <- ppm(X ~ 1, Strauss(7))
  co <- coef(fit)
  se <- if (all(is.finite(co))) sqrt(diag(vcov(fit))) else c(NA, NA)
  seh <- if (all(is.finite(co))) sqrt(diag(vcov(fit, hessian = TRUE))) else c(NA, NA)
  pr <- suppressMessages(profilepl(data.frame(r = grid), Strauss, X ~ 1, verbose = FALSE))
  mc <- kppm(X ~ 1, "MatClust"); th <- kppm(X ~ 1, "Thomas")
  K <- Kest(X, correction = "iso", r = seq(0, 20, length = 513))
  dc <- dclf.test(X, Lest, nsim = 19, fix.n = TRUE, verbose = FALSE)$statistic[[1]]
  ma <- mad.test(X, Lest, nsim = 19, fix.n = TRUE, verbose = FALSE)$statistic[[1]]
  row <- c(co, se, seh, as.numeric(logLik(fit, warn = FALSE)), grid[pr$iopt], max(pr$prof),
           mc$clustpar, mc$mu, mc$Fit$mcfit$opt$value, th$clustpar, th$mu,
           th$Fit$mcfit$opt$value, K$iso[c(101, 257, 513)], dc, ma)
  cat(id, format(row, digits = 15), "\n")
}
"""
COLS = ["logbeta", "loggamma", "se_b", "se_g", "seh_b", "seh_g", "logpl", "ropt", "maxprof",
        "mc_kappa", "mc_scale", "mc_mu", "mc_val", "th_kappa", "th_scale", "th_mu", "th_val",
        "k1", "k2", "k3", "dclf", "mad"]  # fmt: skip


def _have_spatstat() -> bool:
    if shutil.which("Rscript") is None:
        return False
    res = subprocess.run(["Rscript", "-e", "library(spatstat)"], capture_output=True)
    return res.returncode == 0


if not _have_spatstat():
    if os.environ.get("CI", "").lower() == "true":
        pytest.fail("CI must install R with spatstat (r-base-core r-cran-spatstat)")
    pytest.skip("R with spatstat is not installed", allow_module_level=True)


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("spatstat")
    pats = {}
    ss = np.random.SeedSequence(2027).spawn(6)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for i, s in enumerate(ss):
            rng = np.random.default_rng(s)
            if i < 3:
                proc = Strauss(100, 7.0, (0.2, 0.5, 0.8)[i])
            else:
                proc = MaternCluster(r0=(4.0, 5.0, 7.0)[i - 3], mu=100 / 6, parents=6)
            pats[f"p{i}"] = np.asarray(proc.sample(W, rng))
            pd.DataFrame(pats[f"p{i}"], columns=["x", "y"]).to_csv(tmp / f"p{i}.csv", index=False)
    (tmp / "ref.R").write_text(R_SCRIPT)
    grid = ",".join(repr(float(g)) for g in GRID)
    res = subprocess.run(["Rscript", str(tmp / "ref.R"), str(tmp), grid],
                         capture_output=True, text=True, timeout=300, check=True)  # fmt: skip
    rows = {}
    for line in res.stdout.splitlines():
        parts = line.split()
        rows[parts[0]] = dict(zip(COLS, (float(v) for v in parts[1:]), strict=True))
    return pats, rows


@pytest.mark.parametrize("pid", [f"p{i}" for i in range(6)])
def test_strauss_pseudo_likelihood_agrees(reference, pid):
    pats, rows = reference
    xy, ref = pats[pid], rows[pid]
    f = F.strauss_mple(xy, W, 7.0)
    # tolerances: the same quadrature and the same estimator, so only rounding differs
    assert np.log(f.beta) == pytest.approx(ref["logbeta"], rel=1e-6)
    assert np.log(f.gamma) == pytest.approx(ref["loggamma"], rel=1e-6, abs=1e-8)
    assert f.logpl == pytest.approx(ref["logpl"], rel=1e-8)
    assert f.se_log_beta == pytest.approx(ref["se_b"], rel=1e-5, nan_ok=True)
    assert f.se_log_gamma == pytest.approx(ref["se_g"], rel=1e-5, nan_ok=True)
    assert f.se_log_beta_hessian == pytest.approx(ref["seh_b"], rel=1e-5, nan_ok=True)
    assert f.se_log_gamma_hessian == pytest.approx(ref["seh_g"], rel=1e-5, nan_ok=True)
    prof = F.fit_strauss(xy, W, r=GRID)
    assert prof.table["logpl"].max() == pytest.approx(ref["maxprof"], rel=1e-8)
    if not prof.fit.hard_core:
        assert prof.fit.r == pytest.approx(ref["ropt"])


@pytest.mark.parametrize("pid", [f"p{i}" for i in range(6)])
def test_k_and_global_test_statistics_agree(reference, pid):
    pats, rows = reference
    xy, ref = pats[pid], rows[pid]
    k = F.k_isotropic(xy, W, r=np.linspace(0, 20, 513))["k"].to_numpy()
    np.testing.assert_allclose(k[[100, 256, 512]], [ref["k1"], ref["k2"], ref["k3"]], rtol=1e-9)
    rng = np.random.default_rng(0)
    assert F.csr_test(xy, W, rng, nsim=1, test="dclf").statistic == pytest.approx(
        ref["dclf"], rel=1e-8
    )
    assert F.csr_test(xy, W, rng, nsim=1, test="mad").statistic == pytest.approx(
        ref["mad"], rel=1e-8
    )


@pytest.mark.parametrize("pid", ["p3", "p4", "p5"])
@pytest.mark.parametrize("model", ["matern", "thomas"])
def test_minimum_contrast_agrees(reference, pid, model):
    pats, rows = reference
    xy, ref = pats[pid], rows[pid]
    pre = "mc" if model == "matern" else "th"
    f = F.fit_cluster(xy, W, model=model)
    # spatstat stops its one Nelder-Mead where it meets its tolerance; the contrast found here
    # is never worse than spatstat's, and the parameters agree to 1 %
    assert f.contrast <= ref[f"{pre}_val"] * (1 + 1e-6)
    assert f.kappa == pytest.approx(ref[f"{pre}_kappa"], rel=0.01)
    assert f.scale == pytest.approx(ref[f"{pre}_scale"], rel=0.01)
    assert f.mu == pytest.approx(ref[f"{pre}_mu"], rel=0.01)


# -- points on tile edges: spatstat's grid1index counts them in the tile below -----------------
EDGE_SCRIPT = r"""
suppressMessages(library(spatstat))
args <- commandArgs(TRUE)
d <- read.csv(args[1])
A <- ppp(d$x, d$y, window = owin(c(0, 64), c(0, 96)))
B <- swedishpines
write.csv(data.frame(x = B$x, y = B$y), args[2], row.names = FALSE)
g <- spatstat.geom:::gridindex(d$x, d$y, c(0, 64), c(0, 96), 32, 32)$index
cat("tiles", g, "\n")
for (r in c(3, 5, 7, 10)) for (nm in c("A", "B")) {
  # glm's default tolerance (1e-8 on the deviance) leaves up to 5e-8 in gamma: converge fully
  fit <- ppm(get(nm) ~ 1, Strauss(r), gcontrol = list(epsilon = 1e-14, maxit = 100))
  cat(nm, r, format(c(coef(fit), as.numeric(logLik(fit, warn = FALSE))), digits = 17), "\n")
}
"""


@pytest.fixture(scope="module")
def edge_reference(tmp_path_factory):
    """An integer pattern in [0, 64] × [0, 96] (32 × 32 tiles of 2 × 3: every even x and every
    y divisible by 3 on a tile edge, the window's edges included) and spatstat's Swedish pines
    (integer decimetres in [0, 96] × [0, 100], tiles 3 wide: a third of the points on an edge)."""
    tmp = tmp_path_factory.mktemp("edges")
    rng = np.random.default_rng(2031)
    cells = rng.choice(65 * 97, size=120, replace=False)
    xy = np.column_stack([cells % 65, cells // 65]).astype(float)
    xy[:4] = [[0.0, 30.0], [64.0, 51.0], [22.0, 0.0], [40.0, 96.0]]  # on the window's edges
    xy = np.unique(xy, axis=0)
    pd.DataFrame(xy, columns=["x", "y"]).to_csv(tmp / "a.csv", index=False)
    (tmp / "edges.R").write_text(EDGE_SCRIPT)
    res = subprocess.run(["Rscript", str(tmp / "edges.R"), str(tmp / "a.csv"), str(tmp / "b.csv")],
                         capture_output=True, text=True, timeout=300, check=True)  # fmt: skip
    rows, tiles = {}, None
    for line in res.stdout.splitlines():
        parts = line.split()
        if parts[0] == "tiles":
            tiles = np.array([int(v) for v in parts[1:]])
        else:
            rows[(parts[0], float(parts[1]))] = [float(v) for v in parts[2:]]
    pines = pd.read_csv(tmp / "b.csv").to_numpy(float)
    pats = {
        "A": (xy, Window.rectangle(0, 0, 64, 96)),
        "B": (pines, Window.rectangle(0, 0, 96, 100)),
    }
    return pats, rows, tiles


def test_tiles_are_numbered_as_spatstat_numbers_them(edge_reference):
    pats, _, tiles = edge_reference
    xy, win = pats["A"]
    assert np.mean(xy[:, 0] % 2 == 0) > 0.4 and np.mean(xy[:, 1] % 3 == 0) > 0.25
    np.testing.assert_array_equal(FQ._tile_of(xy, win.bounds, 32), tiles - 1)


@pytest.mark.parametrize("name", ["A", "B"])
@pytest.mark.parametrize("r", [3.0, 5.0, 7.0, 10.0])
def test_strauss_fit_agrees_with_points_on_tile_edges(edge_reference, name, r):
    pats, rows, _ = edge_reference
    (xy, win), (logbeta, loggamma, logpl) = pats[name], rows[(name, r)]
    f = F.strauss_mple(xy, win, r)
    # counted in the tile above instead (floor), they differ by 0.02-0.9 %
    assert f.beta == pytest.approx(np.exp(logbeta), rel=1e-9)
    assert f.gamma == pytest.approx(np.exp(loggamma), rel=1e-9)
    assert f.logpl == pytest.approx(logpl, rel=1e-12)

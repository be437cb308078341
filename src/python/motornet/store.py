"""store.py - a motornet campaign store (SQLite), read-only, as pandas DataFrames; and any
stored realization run again in process with its own parameters and seed."""
import json
import os
import sqlite3
import threading
import urllib.request

import numpy as np
import pandas as pd

from . import core, params

# The store's schema version this package reads (schema/*.sql; PRAGMA user_version).
SCHEMA_VERSION = 7
# A point's parameters, in job-file order (its settings follow, from the settings JSON).
# The text columns; every other column is a number (NULL: nan), whatever SQLite returned.
_TEXT = {"campaign", "created", "code_version", "motor", "motor_span", "hash", "quantity",
         "status", "error", "stop_reason", "measure", "method", "fallback", "preset"}
_PARAMS = "p.W, p.Q, p.kappa, p.rho_m, p.f0, p.sigma_m, p.motor, p.motor_span, p.n_sub"
# The order of the points, that of `motornet summary`: by campaign, then by the parameters.
_ORDER = ("c.id, p.W, p.Q, p.kappa, p.rho_m, p.f0, p.motor, p.motor_span, p.n_sub, p.settings, "
          "p.id")


def _settings_columns(df):
    """The settings JSON of each point as columns, in place of `settings`: measure, perturb,
    motor_eps ...; the relaxer's as method, ftol, max_iter, max_seconds; the ramp's as
    ramp_min, ramp_max, ramp_steps, ramp_spacing, ramp_sigma_c_factor."""
    rows = []
    for text in df.pop("settings"):
        flat = {}
        for key, value in json.loads(text).items():
            if isinstance(value, dict):
                for k, v in value.items():
                    flat[k if key == "relax" else key + "_" + k] = v
            else:
                flat[key] = value
        rows.append(flat)
    settings = pd.DataFrame(rows, index=df.index)
    return pd.concat([df, settings], axis=1)


def _unsigned(seeds):
    """Seeds as the program prints them: SQLite holds the 64-bit seeds as signed integers."""
    return seeds.astype(np.int64).astype(np.uint64)


class Store:
    """A campaign store opened read-only (nothing here writes to it, so a running campaign may
    share it). Store(path) raises FileNotFoundError, or ValueError for a file that is not a
    store of this version."""

    def __init__(self, path):
        if not os.path.exists(path):
            raise FileNotFoundError("%s: no such file" % path)
        self.path = path
        uri = "file:%s?mode=ro" % urllib.request.pathname2url(os.path.abspath(path))
        self._db = sqlite3.connect(uri, uri=True, check_same_thread=False)
        self._lock = threading.Lock()  # one connection, queried from any thread
        try:
            version = self._db.execute("PRAGMA user_version").fetchone()[0]
        except sqlite3.DatabaseError as e:
            raise ValueError("%s: not a motornet store (%s)" % (path, e)) from None
        if version == 0:
            raise ValueError("%s: not a motornet store (no schema version)" % path)
        if version != SCHEMA_VERSION:
            raise ValueError(
                "%s: a store of schema version %d, this package reads version %d%s" % (
                    path, version, SCHEMA_VERSION, ": `motornet status --db %s` migrates it" % path
                    if version < SCHEMA_VERSION else ""))

    def close(self):
        self._db.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def _frame(self, sql, args=()):
        with self._lock:
            df = pd.read_sql_query(sql, self._db, params=args)
        for col in df.columns:
            if df[col].dtype == object and col not in _TEXT and col != "settings":
                df[col] = pd.to_numeric(df[col])
        return df.rename(columns=params.job_name)  # rho_m -> rho_M: the job file's names

    def campaigns(self):
        """One row per campaign: its name, seed, creation time and code version, its points
        and realizations by status, and its realizations rule (min, max; adaptive with target
        and quantity)."""
        return self._frame("""
            SELECT c.name AS campaign, c.id AS campaign_id, c.seed, c.created, c.code_version,
                   (SELECT count(*) FROM points p WHERE p.campaign_id = c.id) AS points,
                   count(r.id) AS realizations,
                   coalesce(sum(r.status = 'done'), 0) AS done,
                   coalesce(sum(r.status = 'failed'), 0) AS failed,
                   coalesce(sum(r.status IN ('pending', 'running')), 0) AS pending,
                   coalesce(cr.adaptive, 0) AS adaptive, cr.min, cr.max, cr.target, cr.quantity
            FROM campaigns c
            LEFT JOIN points p ON p.campaign_id = c.id
            LEFT JOIN realizations r ON r.point_id = p.id
            LEFT JOIN campaign_rules cr ON cr.campaign_id = c.id
            GROUP BY c.id ORDER BY c.id""")

    def _campaign_clause(self, campaign):
        if campaign is None:
            return "", ()
        names = set(self.campaigns()["campaign"])
        if campaign not in names:
            raise KeyError("campaign '%s' is not in %s; it holds: %s" % (
                campaign, self.path, ", ".join(sorted(names)) or "(no campaigns)"))
        return "WHERE c.name = ?", (campaign,)

    def points(self, campaign=None):
        """One row per point (of one campaign, or all; in the order of `motornet summary`: by
        campaign, then by the parameters): its parameters (W, Q, kappa, rho_M,
        f0, sigma_M = rho_M f0, motor, motor_span, n_sub, then its settings: measure, method,
        ftol, ...), the counts n (done), n_unstable (done with G < 0, left out of the means),
        failed and pending, and point_summary's means over the stable realizations with their
        standard errors (G, G_se, G_G0, G_G0_se, Gamma, Gamma_se, sigma_c, sigma_c_se) and the
        motor-free twin's G0 and Gamma0: the numbers of `motornet summary --csv`."""
        where, args = self._campaign_clause(campaign)
        df = self._frame("""
            SELECT c.name AS campaign, p.id AS point_id, %s, p.settings,
                   s.n, s.n_unstable,
                   (SELECT count(*) FROM realizations r
                    WHERE r.point_id = p.id AND r.status = 'failed') AS failed,
                   (SELECT count(*) FROM realizations r
                    WHERE r.point_id = p.id AND r.status IN ('pending', 'running')) AS pending,
                   s.G, s.G_se, s.G_G0, s.G_G0_se, s.Gamma, s.Gamma_se, s.sigma_c, s.sigma_c_se,
                   s.G0, s.Gamma0, p.hash
            FROM points p JOIN campaigns c ON c.id = p.campaign_id
            JOIN point_summary s ON s.point_id = p.id
            %s ORDER BY %s""" % (_PARAMS, where, _ORDER), args)
        return _settings_columns(df)

    def realizations(self, campaign=None):
        """One row per realization (of one campaign, or all): its id, point and parameters,
        idx, seed, status (done, failed, pending, running), attempts, error, and for a done
        one its results (G, G_fd, G0, G_G0 = G / G0, G_aff, Gamma, Gamma0, sigma_c, energies,
        folded fractions, shear_unstable ...) and how the relaxer did (iterations,
        stop_reason, relax_fallback, wall_s)."""
        where, args = self._campaign_clause(campaign)
        df = self._frame("""
            SELECT c.name AS campaign, r.id AS realization_id, r.point_id, %s, p.settings,
                   r.idx, r.seed, r.status, r.attempts, r.error,
                   s.G, s.G_fd, s.G0, s.G / s.G0 AS G_G0, s.G_aff, s.Gamma, s.Gamma0, s.sigma_c,
                   s.energy, s.e_stretch, s.e_bend, s.e_motor, s.bend_fraction, s.sigma0,
                   s.folded_fraction, s.motor_length_mean, s.folded_m1, s.folded_m2,
                   s.folded_m3, s.folded_m4, s.shear_unstable, s.converged, s.max_force,
                   r.iterations, s.evaluations, r.stop_reason, r.relax_fallback, r.wall_s,
                   r.n_nodes, r.n_bonds, s.n_crosslinks, s.n_motors, s.n_filaments, s.maxwell
            FROM realizations r JOIN points p ON p.id = r.point_id
            JOIN campaigns c ON c.id = p.campaign_id
            LEFT JOIN results s ON s.realization_id = r.id
            %s ORDER BY %s, r.idx""" % (_PARAMS, where, _ORDER), args)
        df["seed"] = _unsigned(df["seed"])
        return _settings_columns(df)

    def plot(self, campaign, x, y="G_G0", by=(), title=None, points=None):
        """y against x for a campaign's points, one series per value of the parameters in by
        (a name or a list, e.g. by="motor_span"), with standard-error bars: a matplotlib
        Figure drawn by motornet.plot.quantity_figure, the code of tools/plot_campaign.py (its
        colours, legends, log axes and refusals: a parameter that varies at one x and is not
        in by is a PlotError). points: a subset of self.points(campaign) to draw instead."""
        from . import plot
        rows = self.points(campaign) if points is None else points
        return plot.quantity_figure(rows.rename(columns=params.column), x, y, by, title)

    def curves(self, campaign=None):
        """The strain ramps: one row per done realization (of one campaign, or all) and ramp
        step, with the realization's id, point, parameters, idx and seed, and the step's
        gamma, sigma, K, energy and bend_fraction (the `curves` table)."""
        where, args = self._campaign_clause(campaign)
        df = self._frame("""
            SELECT c.name AS campaign, r.id AS realization_id, r.point_id, %s, r.idx, r.seed,
                   cu.step, cu.gamma, cu.sigma, cu.K, cu.energy, cu.bend_fraction
            FROM curves cu JOIN realizations r ON r.id = cu.realization_id
            JOIN points p ON p.id = r.point_id JOIN campaigns c ON c.id = p.campaign_id
            %s ORDER BY %s, r.idx, cu.step""" % (
            _PARAMS, (where + " AND" if where else "WHERE") + " r.status = 'done'", _ORDER),
            args)
        df["seed"] = _unsigned(df["seed"])
        return df

    def network(self, realization_id, field=False):
        """The stored realization run again in process as `motornet draw --db` does: its
        point's parameters (from the campaign's job files), relaxer and seed, measured as the
        point was but without the ramp, and with the non-affinity too when field. A Result
        (motornet.realize's), whose G is the stored G. KeyError for an unknown id."""
        with self._lock:
            row = self._db.execute(
                "SELECT r.seed, p.hash, p.campaign_id FROM realizations r "
                "JOIN points p ON p.id = r.point_id WHERE r.id = ?",
                (int(realization_id),)).fetchone()
            if row is None:
                raise KeyError("%s: no realization with id %s" % (self.path, realization_id))
            seed, point_hash, campaign_id = row
            yaml = [y for (y,) in self._db.execute(
                "SELECT yaml FROM submissions WHERE campaign_id = ? ORDER BY id DESC",
                (campaign_id,))]
        return core.realize_stored(yaml, point_hash, seed % 2**64, field)

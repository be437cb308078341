"""store_tables.py - the tables of a campaign store (store_db.Reader) as DataFrames: campaigns,
points with their summaries, realizations with their results, the strain ramps' curves; and
what a stored realization needs to run again. The docstrings of motornet.Store say what each
table holds."""
import json

import numpy as np
import pandas as pd

# A point's parameters, in job-file order (its settings follow, from the settings JSON).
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


def campaigns(reader):
    return reader.frame("""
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


def _campaign_clause(reader, campaign):
    """The WHERE clause and its arguments for one campaign (None: all); KeyError naming the
    campaigns the store holds for a name it does not."""
    if campaign is None:
        return "", ()
    names = set(campaigns(reader)["campaign"])
    if campaign not in names:
        raise KeyError("campaign '%s' is not in %s; it holds: %s" % (
            campaign, reader.path, ", ".join(sorted(names)) or "(no campaigns)"))
    return "WHERE c.name = ?", (campaign,)


def points(reader, campaign):
    where, args = _campaign_clause(reader, campaign)
    df = reader.frame("""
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


def realizations(reader, campaign):
    where, args = _campaign_clause(reader, campaign)
    df = reader.frame("""
        SELECT c.name AS campaign, r.id AS realization_id, r.point_id, %s, p.settings,
               r.idx, r.seed, r.status, r.attempts, r.error,
               s.G, s.G_fd, s.G0, s.G / s.G0 AS G_G0, s.G_aff, s.Gamma, s.Gamma0, s.sigma_c,
               s.energy, s.e_stretch, s.e_bend, s.e_motor, s.bend_fraction, s.sigma0,
               s.folded_fraction, s.motor_length_mean, s.folded_m1, s.folded_m2,
               s.folded_m3, s.folded_m4, s.shear_unstable, s.converged, s.max_force,
               r.iterations, s.evaluations, r.stop_reason, r.relax_fallback, r.stop_rule,
               r.stop_ftol, r.wall_s,
               r.n_nodes, r.n_bonds, s.n_crosslinks, s.n_motors, s.n_filaments, s.maxwell
        FROM realizations r JOIN points p ON p.id = r.point_id
        JOIN campaigns c ON c.id = p.campaign_id
        LEFT JOIN results s ON s.realization_id = r.id
        %s ORDER BY %s, r.idx""" % (_PARAMS, where, _ORDER), args)
    df["seed"] = _unsigned(df["seed"])
    return _settings_columns(df)


def curves(reader, campaign):
    where, args = _campaign_clause(reader, campaign)
    df = reader.frame("""
        SELECT c.name AS campaign, r.id AS realization_id, r.point_id, %s, r.idx, r.seed,
               cu.step, cu.gamma, cu.sigma, cu.K, cu.energy, cu.bend_fraction
        FROM curves cu JOIN realizations r ON r.id = cu.realization_id
        JOIN points p ON p.id = r.point_id JOIN campaigns c ON c.id = p.campaign_id
        %s ORDER BY %s, r.idx, cu.step""" % (
        _PARAMS, (where + " AND" if where else "WHERE") + " r.status = 'done'", _ORDER), args)
    df["seed"] = _unsigned(df["seed"])
    return df


def stored_realization(reader, realization_id):
    """(the campaign's job files, newest first; the point's hash; the seed) of a stored
    realization, what motornet.core.realize_stored runs again; KeyError for an unknown id."""
    row = reader.rows("SELECT r.seed, p.hash, p.campaign_id FROM realizations r "
                      "JOIN points p ON p.id = r.point_id WHERE r.id = ?", (int(realization_id),))
    if not row:
        raise KeyError("%s: no realization with id %s" % (reader.path, realization_id))
    seed, point_hash, campaign_id = row[0]
    yaml = [y for (y,) in reader.rows(
        "SELECT yaml FROM submissions WHERE campaign_id = ? ORDER BY id DESC", (campaign_id,))]
    return yaml, point_hash, seed % 2**64

"""store.py - a motornet campaign store (SQLite), read-only, as pandas DataFrames; and any
stored realization run again in process with its own parameters and seed. The connection is
store_db's, the tables' SQL store_tables', the pictures motornet.plot's."""
from . import core, params, store_tables
from .store_db import SCHEMA_VERSION, Reader  # noqa: F401 (SCHEMA_VERSION: the version read)


class Store:
    """A campaign store opened read-only (nothing here writes to it, so a running campaign may
    share it). Store(path) raises FileNotFoundError, or ValueError for a file that is not a
    store of this version."""

    def __init__(self, path):
        self._reader = Reader(path)
        self.path = path

    def close(self):
        self._reader.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def campaigns(self):
        """One row per campaign: its name, seed, creation time and code version, its points
        and realizations by status, and its realizations rule (min, max; adaptive with target
        and quantity)."""
        return store_tables.campaigns(self._reader)

    def points(self, campaign=None):
        """One row per point (of one campaign, or all; in the order of `motornet summary`: by
        campaign, then by the parameters): its parameters (W, Q, kappa, rho_M,
        f0, sigma_M = rho_M f0, motor, motor_span, n_sub, then its settings: measure, method,
        ftol, ...), the counts n (done), n_unstable (done with G < 0, left out of the means),
        failed and pending, and point_summary's means over the stable realizations with their
        standard errors (G, G_se, G_G0, G_G0_se, Gamma, Gamma_se, sigma_c, sigma_c_se) and the
        motor-free twin's G0 and Gamma0: the numbers of `motornet summary --csv`."""
        return store_tables.points(self._reader, campaign)

    def realizations(self, campaign=None):
        """One row per realization (of one campaign, or all): its id, point and parameters,
        idx, seed, status (done, failed, pending, running), attempts, error, and for a done
        one its results (G, G_fd, G0, G_G0 = G / G0, G_aff, Gamma, Gamma0, sigma_c, energies,
        folded fractions, shear_unstable ...) and how the relaxer did (iterations,
        stop_reason, relax_fallback, stop_rule and stop_ftol: what ended the main relaxation,
        ftol or G, and at which tolerance; wall_s)."""
        return store_tables.realizations(self._reader, campaign)

    def curves(self, campaign=None):
        """The strain ramps: one row per done realization (of one campaign, or all) and ramp
        step, with the realization's id, point, parameters, idx and seed, and the step's
        gamma, sigma, K, energy and bend_fraction (the `curves` table)."""
        return store_tables.curves(self._reader, campaign)

    def plot(self, campaign, x, y="G_G0", by=(), title=None, points=None):
        """y against x for a campaign's points, one series per value of the parameters in by
        (a name or a list, e.g. by="motor_span"), with standard-error bars: a matplotlib
        Figure drawn by motornet.plot.quantity_figure, the code of tools/plot_campaign.py (its
        colours, legends, log axes and refusals: a parameter that varies at one x and is not
        in by is a PlotError). points: a subset of self.points(campaign) to draw instead."""
        from . import plot
        rows = self.points(campaign) if points is None else points
        return plot.quantity_figure(rows.rename(columns=params.column), x, y, by, title)

    def network(self, realization_id, field=False):
        """The stored realization run again in process as `motornet draw --db` does: its
        point's parameters (from the campaign's job files), relaxer and seed, measured as the
        point was but without the ramp, and with the non-affinity too when field. A Result
        (motornet.realize's), whose G is the stored G. KeyError for an unknown id."""
        yaml, point_hash, seed = store_tables.stored_realization(self._reader, realization_id)
        return core.realize_stored(yaml, point_hash, seed, field)

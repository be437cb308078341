"""motornet.params - the parameters of a grid point, named as the job file writes them and as
the store's columns (points, point_summary) hold them: one mapping for every tool.

The job file (jobs/example.yaml) writes rho_M and sigma_M; the store's columns are rho_m and
sigma_m (SQLite's column names ignore case, so SQL accepts both). Wherever a user names a
parameter (the plot tool, the report, the Python package), both spellings are accepted:

    column("rho_M") == column("rho_m") == "rho_m"      # the store's column
    job_name("rho_m") == job_name("rho_M") == "rho_M"  # the job file's name, for labels
    column("G_G0") == "G_G0"                           # any other column passes unchanged

PARAMS lists the point's parameters in the job file's order, as (job name, column); sigma_M
is not a job key but the column rho_m * f0 that a grid varies with them. SETTINGS is the
column of a point's measurement and relaxer settings (twin points differ only there).
Needs nothing beyond the standard library, nor the C library.
"""

PARAMS = (
    ("W", "W"),
    ("Q", "Q"),
    ("kappa", "kappa"),
    ("rho_M", "rho_m"),
    ("f0", "f0"),
    ("sigma_M", "sigma_m"),
    ("motor", "motor"),
    ("motor_span", "motor_span"),
    ("n_sub", "n_sub"),
)
SETTINGS = "settings"

COLUMNS = tuple(c for _, c in PARAMS)
_TO_COLUMN = dict(PARAMS)
_TO_COLUMN.update((c, c) for _, c in PARAMS)
_TO_JOB = {c: j for j, c in PARAMS}

# Units and meaning for axis labels, by column.
UNITS = {
    "kappa": "kappa (mu l0^2)",
    "rho_m": "rho_M",
    "f0": "f0 (mu)",
    "sigma_m": "sigma_M = rho_M f0 (mu / l0)",
    "G": "G (mu / l0)",
    "G_G0": "G / G0",
    "Gamma": "Gamma (non-affinity)",
    "sigma_c": "sigma_c (mu / l0)",
}


def column(name):
    """The store's column for a parameter named either way (rho_M or rho_m -> rho_m); any
    other name (a measured column such as G_G0) unchanged."""
    return _TO_COLUMN.get(name, name)


def job_name(name):
    """The job file's name of a parameter named either way (rho_m -> rho_M); any other name
    unchanged."""
    return _TO_JOB.get(column(name), name)


def is_param(name):
    """Whether name (either spelling) is a parameter of a point."""
    return column(name) in _TO_JOB


def label(name):
    """An axis label: the job file's name with its unit (kappa (mu l0^2), G / G0, ...)."""
    return UNITS.get(column(name), job_name(name))

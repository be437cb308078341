"""report_data.py - what `motornet report` shows of a store, read from it (read-only).

Everything here is plain data (dicts and lists) for report_html.py to render. The means and
standard errors are the store's own point_summary view (the owner of those formulas); the
adaptive state of a point is `motornet summary --csv`'s (the owner of the sampling rule);
this module only collects, orders and counts.
"""
import difflib
import json
import os
import sqlite3
import subprocess

# The parameters of a point, as the job file names them, with the store's column.
PARAMS = [("W", "W"), ("Q", "Q"), ("kappa", "kappa"), ("rho_M", "rho_m"), ("f0", "f0"),
          ("motor", "motor"), ("motor_span", "motor_span"), ("n_sub", "n_sub")]
# The measured quantities of a point: (name, point_summary column or None, label).
QUANTITIES = [("G", "G / (mu / l0)"), ("G_G0", "G / G0"), ("Gamma", "non-affinity Gamma"),
              ("sigma_c", "sigma_c / (mu / l0)"), ("folded", "folded fraction")]
NUMERIC_AXES = {"W", "Q", "kappa", "rho_M", "f0", "n_sub"}


class Bad(Exception):
    """Bad input: the message is printed, nothing is written and the exit status is 2."""


def open_store(path):
    """The store at path, read-only; Bad if it is not a readable motornet store."""
    if not os.path.exists(path):
        raise Bad("%s: no such file" % path)
    try:
        con = sqlite3.connect("file:%s?mode=ro" % os.path.abspath(path), uri=True)
        tables = {r[0] for r in con.execute("SELECT name FROM sqlite_master")}
    except sqlite3.DatabaseError as e:
        raise Bad("%s: not a SQLite database (%s)" % (path, e))
    need = {"campaigns", "points", "realizations", "results", "point_summary"}
    if not need <= tables:
        raise Bad("%s: not a motornet store (it has no %s table)"
                  % (path, ", ".join(sorted(need - tables))))
    con.row_factory = sqlite3.Row
    return con


def campaign_names(con, wanted):
    """The campaigns to report, in the store's order; Bad (with a did-you-mean) for a name the
    store does not have."""
    names = [r[0] for r in con.execute("SELECT name FROM campaigns ORDER BY id")]
    if not names:
        raise Bad("the store holds no campaign")
    for w in wanted:
        if w not in names:
            close = difflib.get_close_matches(w, names, n=1)
            hint = " (did you mean '%s'?)" % close[0] if close else ""
            raise Bad("no campaign named '%s'%s; the store has: %s" % (w, hint, ", ".join(names)))
    return [n for n in names if n in wanted] if wanted else names


def adaptive_states(motornet, db):
    """{point_id: state} from `motornet summary --csv` (empty where not adaptive)."""
    out = subprocess.run([motornet, "summary", "--db", db, "--csv"], capture_output=True,
                         text=True)
    if out.returncode != 0:
        raise Bad("motornet summary failed: %s" % out.stderr.strip())
    lines = out.stdout.splitlines()
    if not lines:
        return {}
    head = lines[0].split(",")
    states = {}
    if "point_id" not in head:
        return states
    for line in lines[1:]:
        row = dict(zip(head, line.split(",")))
        states[int(row["point_id"])] = row.get("adaptive", "")
    return states


def _points(con, cid):
    """The points of a campaign with their means, counts and settings."""
    rows = con.execute(
        """SELECT s.*, p.canonical,
             (SELECT count(*) FROM realizations r WHERE r.point_id = s.point_id
                AND r.status = 'failed') AS failed,
             (SELECT count(*) FROM realizations r WHERE r.point_id = s.point_id
                AND r.status IN ('pending', 'running')) AS to_run,
             (SELECT count(*) FROM realizations r WHERE r.point_id = s.point_id) AS total,
             (SELECT avg(x.folded_fraction) FROM realizations r JOIN results x
                ON x.realization_id = r.id WHERE r.point_id = s.point_id
                AND r.status = 'done' AND coalesce(x.shear_unstable, 0) = 0) AS folded,
             (SELECT CASE WHEN count(x.folded_fraction) > 1 THEN
                sqrt((sum(x.folded_fraction * x.folded_fraction)
                      - sum(x.folded_fraction) * sum(x.folded_fraction)
                        / count(x.folded_fraction))
                     / (count(x.folded_fraction) - 1) / count(x.folded_fraction)) END
                FROM realizations r JOIN results x ON x.realization_id = r.id
                WHERE r.point_id = s.point_id AND r.status = 'done'
                AND coalesce(x.shear_unstable, 0) = 0) AS folded_se,
             (SELECT total(r.wall_s) FROM realizations r WHERE r.point_id = s.point_id)
                AS cpu_s
           FROM point_summary s JOIN points p ON p.id = s.point_id
           WHERE s.campaign_id = ?""", (cid,)).fetchall()
    pts = []
    for r in rows:
        pt = {name: r[col] for name, col in PARAMS}
        pt.update({k: r[k] for k in r.keys() if k not in dict(PARAMS).values()})
        pt["folded"] = r["folded"] if (r["rho_m"] or 0) > 0 else None
        pt["folded_se"] = r["folded_se"] if (r["rho_m"] or 0) > 0 else None
        pts.append(pt)
    pts.sort(key=lambda p: tuple(p[n] for n, _ in PARAMS) + (p["settings"],))
    return pts


def _failures(con, cid, db):
    rows = con.execute(
        """SELECT r.id, r.point_id, r.idx, r.seed, r.attempts, r.error, r.stop_reason
           FROM realizations r JOIN points p ON p.id = r.point_id
           WHERE p.campaign_id = ? AND r.status = 'failed' ORDER BY r.point_id, r.idx""",
        (cid,)).fetchall()
    # draw --db reruns a stored realization with its own parameters, relaxer and seed, and
    # says how it ended (motornet.Store(db).network(id) does the same in Python)
    return [dict(r, rerun="motornet draw --db %s --realization %d --out r%d.svg"
                 % (db, r["id"], r["id"])) for r in rows]


def _varying(points):
    """The parameters that take more than one value, and the fixed ones with their value."""
    vary, fixed = [], {}
    for name, _ in PARAMS:
        vals = sorted({p[name] for p in points}, key=str)
        if len(vals) > 1:
            vary.append(name)
        elif vals:
            fixed[name] = vals[0]
    if len({p["settings"] for p in points}) > 1:
        vary.append("settings")
    return vary, fixed


def _twins(points):
    """Groups of points with equal parameters that differ in their settings (a rerun)."""
    groups = {}
    for p in points:
        groups.setdefault(tuple(p[n] for n, _ in PARAMS), []).append(p)
    return [g for g in groups.values() if len(g) > 1]


def campaign(con, name, db, states):
    """Everything the page of one campaign shows."""
    c = dict(con.execute("SELECT * FROM campaigns WHERE name = ?", (name,)).fetchone())
    cid = c["id"]
    c["submissions"] = [dict(r) for r in con.execute(
        "SELECT submitted, code_version, new_points, new_realizations FROM submissions "
        "WHERE campaign_id = ? ORDER BY id", (cid,))]
    rule = con.execute("SELECT * FROM campaign_rules WHERE campaign_id = ?", (cid,)).fetchone() \
        if _has_table(con, "campaign_rules") else None
    c["rule"] = dict(rule) if rule else None
    counts = dict(con.execute(
        """SELECT count(*) AS total, total(r.status = 'done') AS done,
             total(r.status = 'failed') AS failed, total(r.status = 'pending') AS pending,
             total(r.status = 'running') AS running, total(r.wall_s) AS cpu_s,
             total(r.status = 'done' AND coalesce(x.shear_unstable, 0) = 1) AS unstable
           FROM realizations r JOIN points p ON p.id = r.point_id
           LEFT JOIN results x ON x.realization_id = r.id WHERE p.campaign_id = ?""",
        (cid,)).fetchone())
    c["counts"] = {k: int(v) if k != "cpu_s" else v for k, v in counts.items()}
    c["points"] = _points(con, cid)
    q = c["rule"]["quantity"] if c["rule"] and c["rule"]["adaptive"] else None
    for p in c["points"]:
        p["state"] = states.get(p["point_id"], "")
        # the relative standard error the rule compares with its target
        p["rel_se"] = (p[q + "_se"] / abs(p[q]) if q and p.get(q) and p.get(q + "_se") is not None
                       else None)
    c["states"] = {}
    for p in c["points"]:
        if p["state"]:
            c["states"][p["state"]] = c["states"].get(p["state"], 0) + 1
    c["vary"], c["fixed"] = _varying(c["points"])
    c["twins"] = _twins(c["points"])
    c["failures"] = _failures(con, cid, db)
    c["settings"] = sorted({p["settings"] for p in c["points"]})
    c["measure"] = _measured(c["settings"])
    c["first_done"] = dict(con.execute(
        """SELECT r.point_id, min(r.id) FROM realizations r JOIN points p ON p.id = r.point_id
           WHERE p.campaign_id = ? AND r.status = 'done' GROUP BY r.point_id""", (cid,)))
    return c


def _measured(settings):
    """The union of the measurements the points' settings ask for."""
    m = set()
    for s in settings:
        try:
            m |= set(str(json.loads(s).get("measure", "")).replace("+", ",").split(","))
        except ValueError:
            pass
    return sorted(x for x in m if x)


def _has_table(con, name):
    return con.execute("SELECT 1 FROM sqlite_master WHERE name = ?", (name,)).fetchone() is not None


def stiffening(c):
    """Where G/G0 rises, per series: for each value of the varying parameters other than the
    motor axis (f0, else rho_M), the first motor value whose mean G/G0 is more than two
    standard errors above 1, the largest mean with its error, and the relative standard errors.
    Empty when the campaign has no motors or no G/G0."""
    axis = next((a for a in ("f0", "rho_M") if a in c["vary"]), None)
    pts = [p for p in c["points"] if p.get("G_G0") is not None]
    if axis is None or not pts:
        return axis, []
    others = [a for a in c["vary"] if a not in (axis, "settings")]
    series = {}
    for p in pts:
        series.setdefault(tuple(p[a] for a in others), []).append(p)
    out = []
    for key in sorted(series, key=str):
        s = sorted(series[key], key=lambda p: p[axis])
        rise = next((p for p in s if p["G_G0_se"] is not None and p[axis] > 0
                     and p["G_G0"] - 1 > 2 * p["G_G0_se"]), None)
        top = max(s, key=lambda p: p["G_G0"])
        rse = sorted(p["G_G0_se"] / p["G_G0"] for p in s
                     if p["G_G0_se"] is not None and p["G_G0"] > 0 and p[axis] > 0)
        out.append({"series": ", ".join("%s = %s" % (a, v) for a, v in zip(others, key)),
                    "rise": rise, "top": top, "rse": rse})
    return axis, out

"""store_db.py - the read-only connection to a campaign store: opening it, refusing what is not
a store of this package's schema version, and queries as DataFrames with the store's column
types and the job file's names. One connection, queried from any thread."""
import os
import sqlite3
import threading
import urllib.request

import pandas as pd

from . import params

# The store's schema version this package reads (schema/*.sql; PRAGMA user_version).
SCHEMA_VERSION = 9  # the number of schema/*.sql migrations (test_schema_version checks it)
# The text columns; every other column is a number (NULL: nan), whatever SQLite returned.
_TEXT = {"campaign", "created", "code_version", "motor", "motor_span", "hash", "quantity",
         "status", "error", "stop_reason", "stop_rule", "measure", "method", "fallback", "preset"}


class Reader:
    """A store opened read-only (nothing here writes to it, so a running campaign may share
    it). Reader(path) raises FileNotFoundError, or ValueError for a file that is not a store of
    this version."""

    def __init__(self, path):
        if not os.path.exists(path):
            raise FileNotFoundError("%s: no such file" % path)
        self.path = path
        uri = "file:%s?mode=ro" % urllib.request.pathname2url(os.path.abspath(path))
        self.db = sqlite3.connect(uri, uri=True, check_same_thread=False)
        self._lock = threading.Lock()
        try:
            version = self.db.execute("PRAGMA user_version").fetchone()[0]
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
        self.db.close()

    def frame(self, sql, args=()):
        """The rows of sql as a DataFrame: numbers as numbers, the job file's column names."""
        with self._lock:
            df = pd.read_sql_query(sql, self.db, params=args)
        for col in df.columns:
            if df[col].dtype == object and col not in _TEXT and col != "settings":
                df[col] = pd.to_numeric(df[col])
        return df.rename(columns=params.job_name)  # rho_m -> rho_M: the job file's names

    def rows(self, sql, args=()):
        """The rows of sql as a list of tuples."""
        with self._lock:
            return self.db.execute(sql, args).fetchall()

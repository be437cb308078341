#!/bin/sh
# ship_store.sh - a consistent, compact copy of a campaign store for the repository
# (docs/data/figures.db): SQLite's online backup (safe while a runner writes to the
# source), then rollback-journal mode (a reader of the shipped file needs no -wal/-shm beside
# it; `motornet run` switches a store it writes to back to WAL) and VACUUM. Refuses a result
# above the size limit, since the repository must stay small (25 MB).
#   sh tools/ship_store.sh SRC.db [DST.db]     (DST: docs/data/figures.db; LIMIT_MB=25)
set -eu
src=${1:?usage: sh tools/ship_store.sh SRC.db [DST.db]}
dst=${2:-docs/data/figures.db}
limit=${LIMIT_MB:-25}
[ -f "$src" ] || { echo "ship_store.sh: no store '$src'" >&2; exit 2; }
mkdir -p "$(dirname "$dst")"
tmp=$dst.ship.$$
trap 'rm -f "$tmp"' EXIT
sqlite3 "$src" ".backup '$tmp'"
sqlite3 "$tmp" "PRAGMA journal_mode = DELETE; VACUUM;" >/dev/null
[ "$(sqlite3 "$tmp" "PRAGMA integrity_check")" = ok ] ||
    { echo "ship_store.sh: the copy of $src fails SQLite's integrity check" >&2; exit 1; }
size=$(wc -c <"$tmp")
if [ "$size" -gt $((limit * 1024 * 1024)) ]; then
    echo "ship_store.sh: $dst would be $((size / 1048576)) MB, above LIMIT_MB=$limit" >&2
    exit 1
fi
mv "$tmp" "$dst"
echo "ship_store.sh: $dst ($((size / 1024)) kB) from $src"

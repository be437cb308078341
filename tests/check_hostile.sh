#!/bin/sh
# check_hostile.sh - hostile files, with $MOTORNET (run from the repository root). Database
# paths: a directory, an immutable (unwritable) database, a new and an existing database on a
# read-only mount, a symlink loop, a file that is not SQLite, SQLite files of other programs.
# Job files: 50 MB, 15 MB (just under the 16 MiB cap: must still load, quickly), binary with
# and without NUL bytes, an endless stream (/dev/zero), a directory, nesting 10^5 levels deep
# (lists and mappings), YAML aliases nested nine deep (billion laughs). Each must give a clear
# message naming the file and its problem and a non-zero exit (2 for bad input, 1 for I/O),
# never a crash, a sanitizer report or a hang (60 s), and leave every existing database
# byte-identical (cmp before/after). As root, chmod 000 protects nothing, so "unwritable" is
# `chattr +i` (skipped where the file system has no such attribute) and "read-only" is a
# read-only tmpfs and a read-only bind mount (skipped, with the reason, without the right
# to mount).
set -u
: "${MOTORNET:?set MOTORNET to the motornet binary}"
case $MOTORNET in /*) M=$MOTORNET ;; *) M=$(pwd)/$MOTORNET ;; esac
T=$(mktemp -d /tmp/motornet_hostile.XXXXXX)
mounts=""
cleanup() {
    for m in $mounts; do umount "$m" 2>/dev/null; done
    chattr -i "$T/imm.db" 2>/dev/null
    rm -rf "$T"
}
trap cleanup EXIT
fails=0 n=0 skipped=0
bad() { echo "FAIL $*"; fails=$((fails + 1)); }
skip() { echo "skip $*"; skipped=$((skipped + 1)); }

# expect NAME STATUS PATTERN UNCHANGED-FILE|- COMMAND...: the exit status, a stderr line
# matching PATTERN, no crash, and the file byte-identical afterwards.
expect() {
    name=$1 want=$2 pat=$3 keep=$4; shift 4
    n=$((n + 1))
    [ "$keep" = - ] || cp -p "$keep" "$T/before" 2>/dev/null
    timeout 60 "$@" >"$T/out" 2>"$T/err"
    rc=$?
    msg=$(head -n 1 "$T/err")
    if [ $rc -eq 124 ]; then bad "$name: still running after 60 s"
    elif grep -Eq "Sanitizer|runtime error|Segmentation|Aborted" "$T/err"; then
        bad "$name: crashed"; head -n 20 "$T/err"
    elif [ $rc -ne "$want" ]; then bad "$name: exit $rc, wanted $want: $msg"
    elif [ -n "$pat" ] && ! grep -Eq -- "$pat" "$T/err"; then bad "$name: message '$msg' does not match '$pat'"
    elif [ "$keep" != - ] && ! cmp -s "$T/before" "$keep"; then bad "$name: $keep changed"
    else echo "ok   $name: exit $rc: $msg"
    fi
}

cat >"$T/job.yaml" <<'YAML'
name: hostile
W: 8
kappa: [1e-3, 1e-2]
realizations: 1
YAML
"$M" run "$T/job.yaml" --db "$T/good.db" --quiet || bad "the reference campaign did not run"
G="$T/good.db"

# ---- database paths
mkdir "$T/dir.db"
expect "db is a directory" 2 "dir.db: not a regular file" - "$M" run "$T/job.yaml" --db "$T/dir.db" --quiet
expect "status of a directory" 2 "not a regular file" - "$M" status --db "$T/dir.db"
ln -s loop_b "$T/loop_a"; ln -s loop_a "$T/loop_b"
expect "db is a symlink loop" 1 "loop_a: cannot open: Too many levels of symbolic links" - \
    "$M" run "$T/job.yaml" --db "$T/loop_a" --quiet
head -c 100000 /dev/urandom >"$T/junk.db"
expect "db is random bytes" 2 "junk.db: not a SQLite database" "$T/junk.db" \
    "$M" run "$T/job.yaml" --db "$T/junk.db" --quiet
printf 'name,G\nx,1\n' >"$T/text.db"
expect "db is a text file" 2 "text.db: not a SQLite database" "$T/text.db" \
    "$M" run "$T/job.yaml" --db "$T/text.db" --quiet
expect "status of random bytes" 2 "not a SQLite database" "$T/junk.db" "$M" status --db "$T/junk.db"
sqlite3 "$T/other.db" "CREATE TABLE notes (t TEXT); INSERT INTO notes VALUES ('mine');"
expect "db of another program" 2 "other.db: a SQLite database of another application" "$T/other.db" \
    "$M" run "$T/job.yaml" --db "$T/other.db" --quiet
sqlite3 "$T/appid.db" "PRAGMA application_id = 1598903374; PRAGMA user_version = 7;"
expect "db with another application_id" 2 "another application \(application_id 0x5f4d544e" "$T/appid.db" \
    "$M" run "$T/job.yaml" --db "$T/appid.db" --quiet
expect "status of another program's db" 2 "another application" "$T/other.db" "$M" status --db "$T/other.db"
[ -e "$T/other.db-wal" ] || [ -e "$T/junk.db-wal" ] && bad "a -wal file beside a refused database"

# unwritable: an immutable copy of a real store (root ignores chmod 000)
cp "$G" "$T/imm.db"
if [ "$(id -u)" != 0 ]; then
    chmod 000 "$T/imm.db"
    expect "db unwritable (chmod 000)" 1 "imm.db: cannot" - "$M" run "$T/job.yaml" --db "$T/imm.db" --quiet
    chmod 644 "$T/imm.db"
elif chattr +i "$T/imm.db" 2>/dev/null; then
    expect "db unwritable (chattr +i)" 1 "imm.db: .*(readonly|read-only|Read-only|cannot)" "$T/imm.db" \
        "$M" run "$T/job.yaml" --db "$T/imm.db" --quiet
    expect "status of an immutable db still reads" 0 "" "$T/imm.db" "$M" status --db "$T/imm.db"
    chattr -i "$T/imm.db"
else
    skip "unwritable db: running as root (chmod 000 protects nothing) and chattr +i is not supported here"
fi

# read-only locations: a read-only tmpfs (new db) and a read-only bind mount (existing db)
mkdir "$T/rofs" "$T/rw" "$T/robind"
cp "$G" "$T/rw/r.db"
if mount -t tmpfs -o ro,size=1m tmpfs "$T/rofs" 2>/dev/null; then
    mounts="$T/rofs $mounts"
    expect "new db on a read-only file system" 1 "rofs/new.db: cannot open: .*Read-only file system" - \
        "$M" run "$T/job.yaml" --db "$T/rofs/new.db" --quiet
else
    skip "read-only tmpfs: no permission to mount"
fi
if mount --bind "$T/rw" "$T/robind" 2>/dev/null; then
    mounts="$T/robind $mounts"
    if mount -o remount,bind,ro "$T/robind" 2>/dev/null; then
        expect "existing db on a read-only mount" 1 "robind/r.db: .*Read-only file system" "$T/rw/r.db" \
            "$M" run "$T/job.yaml" --db "$T/robind/r.db" --quiet
    else
        skip "read-only bind mount: cannot remount read-only"
    fi
else
    skip "read-only bind mount: no permission to mount"
fi
expect "db in a missing directory" 1 "nodir/x.db: cannot open: .*No such file or directory" - \
    "$M" run "$T/job.yaml" --db "$T/nodir/x.db" --quiet

# ---- job files, each given with the existing store, which must not change
cp "$G" "$T/keep.db"
K="$T/keep.db"
job() { # name status pattern file: run it against the store
    expect "$1" "$2" "$3" "$K" "$M" run "$4" --db "$K" --quiet
    [ -e "$K-wal" ] && bad "$1: left a -wal beside the store"
}
yes 'kappa: 1e-3 # padding padding padding padding padding padding padding padding' | head -c 52428800 >"$T/huge.yaml"
job "job of 50 MB" 2 "huge.yaml: larger than 16 MiB" "$T/huge.yaml"
{ yes '# padding padding padding padding padding padding padding padding padding padding' |
    head -c 15728640; printf '\nname: big\nW: 8\nrealizations: 1\n'; } >"$T/big.yaml"
expect "job of 15 MB (under the cap) validates" 0 "" - "$M" validate "$T/big.yaml"
head -c 200000 /dev/urandom >"$T/binary.yaml"
printf 'W: 8\0\n' >>"$T/binary.yaml"
job "binary job with NUL bytes" 2 "binary.yaml: contains NUL bytes" "$T/binary.yaml"
head -c 400000 /dev/urandom | tr -d '\000' | head -c 200000 >"$T/binary2.yaml"
job "binary job without NUL bytes" 2 "binary2.yaml:[0-9]+:[0-9]+: YAML syntax error" "$T/binary2.yaml"
job "job is /dev/zero" 2 "/dev/zero: larger than 16 MiB" /dev/zero
job "job is a directory" 2 "dir.db: cannot read: Is a directory" "$T/dir.db"
awk 'BEGIN { printf "kappa: "; for (i = 0; i < 100000; i++) printf "["; for (i = 0; i < 100000; i++) printf "]"; print "" }' >"$T/deep_list.yaml"
job "lists nested 10^5 deep" 2 "deep_list.yaml:1:71: lists and mappings nested more than 64 deep" "$T/deep_list.yaml"
awk 'BEGIN { for (i = 0; i < 100000; i++) printf "["; for (i = 0; i < 100000; i++) printf "]"; print "" }' >"$T/deep_root.yaml"
job "a root list nested 10^5 deep" 2 "deep_root.yaml:1:65: lists and mappings nested more than 64 deep" "$T/deep_root.yaml"
awk 'BEGIN { printf "ramp: "; for (i = 0; i < 100000; i++) printf "{min: "; printf "1"; for (i = 0; i < 100000; i++) printf "}"; print "" }' >"$T/deep_map.yaml"
job "mappings nested 10^5 deep" 2 "deep_map.yaml:1:[0-9]+: lists and mappings nested more than 64 deep" "$T/deep_map.yaml"
{
    echo 'a: &a ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]'
    prev=a
    for x in b c d e f g h i; do echo "$x: &$x [*$prev, *$prev, *$prev, *$prev, *$prev, *$prev, *$prev, *$prev, *$prev]"; prev=$x; done
    echo 'kappa: *i'
} >"$T/laughs.yaml"
job "billion laughs (aliases 9 deep)" 2 "laughs.yaml:2:[0-9]+: aliases are not allowed" "$T/laughs.yaml"
cmp -s "$G" "$K" && echo "ok   the store given with every hostile job is byte-identical to the original" ||
    bad "the store changed"
echo "$n cases, $skipped skipped, $fails failed"
[ $fails -eq 0 ]

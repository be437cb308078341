# lib.sh - the preamble the check_*.sh scripts share; source it from the repository root
# after setting check_name. Gives $M, the binary under test ($MOTORNET) as an absolute path;
# $T, a scratch directory removed at exit; ok/bad, which count failures in $fails; and
# q DB SQL, one sqlite3 query; dump DB, every stored row of every realization but wall times,
# attempts and who ran it, one line each, each point named by $dump_key (default its hash);
# quick_store DB, the store of the quick campaign.
: "${MOTORNET:?set MOTORNET to the motornet binary}"
case $MOTORNET in /*) M=$MOTORNET ;; *) M=$(pwd)/$MOTORNET ;; esac
T=$(mktemp -d "/tmp/motornet_${check_name}.XXXXXX")
trap 'rm -rf "$T"' EXIT
fails=0
ok() { echo "ok   $*"; }
bad() { echo "FAIL $*"; fails=$((fails + 1)); }
q() { sqlite3 "$1" "$2"; }
dump() {
    sqlite3 "$1" "SELECT ${dump_key:-p.hash}, r.idx, r.seed, r.status, r.iterations, r.n_nodes,
        r.n_bonds, r.stop_reason, printf('%.17g|%.17g|%.17g|%.17g|%.17g|%.17g|%.17g|%.17g|%.17g|%.17g',
        s.G, s.G_fd, s.G0, s.G_aff, s.Gamma, s.sigma_c, s.energy, s.bend_fraction, s.sigma0,
        s.max_force), s.converged, s.folded_fraction, s.n_crosslinks, s.n_motors, s.n_filaments,
        s.maxwell, s.evaluations,
        (SELECT group_concat(printf('%d:%.17g:%.17g:%.17g:%.17g:%.17g', c.step, c.gamma, c.sigma,
                c.K, c.energy, c.bend_fraction), ';') FROM curves c WHERE c.realization_id = r.id)
        FROM realizations r JOIN points p ON p.id = r.point_id
        LEFT JOIN results s ON s.realization_id = r.id ORDER BY p.hash, r.idx"
}
# quick_store DB: the store of jobs/quick.yaml as it is, into DB: a copy of the one make check
# makes once beside the binary (build/tests/quick.db) when that is newer than the binary and
# the job, else run here.
quick_store() {
    qs=$(dirname "$M")/tests/quick.db
    if [ "$qs" -nt "$M" ] && [ "$qs" -nt jobs/quick.yaml ]; then cp "$qs" "$1"
    else "$M" run jobs/quick.yaml --db "$1" --quiet; fi
}

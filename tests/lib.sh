# lib.sh - the preamble the check_*.sh scripts share; source it from the repository root
# after setting check_name. Gives $M, the binary under test ($MOTORNET) as an absolute path;
# $T, a scratch directory removed at exit; ok/bad, which count failures in $fails; and
# q DB SQL, one sqlite3 query.
: "${MOTORNET:?set MOTORNET to the motornet binary}"
case $MOTORNET in /*) M=$MOTORNET ;; *) M=$(pwd)/$MOTORNET ;; esac
T=$(mktemp -d "/tmp/motornet_${check_name}.XXXXXX")
trap 'rm -rf "$T"' EXIT
fails=0
ok() { echo "ok   $*"; }
bad() { echo "FAIL $*"; fails=$((fails + 1)); }
q() { sqlite3 "$1" "$2"; }

#!/bin/sh
# check_torture.sh - the short crash torture of `make check`: tests/torture.sh with 20 kills
# (SIGKILL, SIGTERM, SIGINT at random moments, resumed each time; integrity, exactly-once and
# identical results asserted). `make torture` runs the long one (300 kills).
exec sh "$(dirname "$0")/torture.sh" "${TORTURE_KILLS:-20}"

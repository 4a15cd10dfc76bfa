#!/usr/bin/env bash
# ctest (MPI build only): a study spread over two MPI ranks equals a single run.
# Usage: mpi_study_test.sh MPIEXEC MPI_STUDY CLI SOURCE_DIR
set -euo pipefail
mpiexec=$1 mpi_study=$2 cli=$3 src=$4
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
study="$src/tests/study/data/synthetic.json"
"$cli" study run "$study" --out "$work/single.h5" > /dev/null 2>&1
"$mpiexec" -n 2 --oversubscribe --allow-run-as-root "$mpi_study" "$study" --out "$work/mpi.h5" --threads 1
"$mpi_study" --compare "$work/single.h5" "$work/mpi.h5"

#!/usr/bin/env bash
# Plans every public field in four modes (single aircraft; three aircraft; sorties from the
# mission start; sorties refilled along the edge) and prints one line per plan: mode, field and
# the SHA-256 of the plan GeoJSON and that of its mission files. Two runs print the same lines when
# the plans are byte-identical, so a refactor is checked with
#   scripts/plan-digest.sh > before.txt; (change); scripts/plan-digest.sh > after.txt; diff before.txt after.txt
# Usage: scripts/plan-digest.sh [AGRI_CLI]   (default: target/debug/agri-cli, built first)
# Environment: DIGEST_OPTS, more options for every plan (e.g. "--autopilot generic", whose item
# budget cuts no mission, to compare plans with those of a build without the budget).
set -euo pipefail
cd "$(dirname "$0")/.."
cli="${1:-}"
if [ -z "$cli" ]; then
    cargo build -q -p agri-cli
    cli=target/debug/agri-cli
fi
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
sorties=(--tank-l 20 --rate-l-ha 20 --endurance-min 12)
for f in fields/*.geojson; do
    name="$(basename "$f" .geojson)"
    for mode in single fleet3 sorties edge; do
        case "$mode" in
            single) opts=() ;;
            fleet3) opts=(--vehicles 3) ;;
            sorties) opts=("${sorties[@]}") ;;
            edge) opts=("${sorties[@]}" --refill edge) ;;
        esac
        rm -rf "${out:?}"/*
        # shellcheck disable=SC2086
        if "$cli" plan --width 5 "${opts[@]}" ${DIGEST_OPTS:-} "$f" -o "$out/p.geojson" --mission "$out/m.plan" >/dev/null 2>"$out/err"; then
            sum="plan $(sha256sum < "$out/p.geojson" | cut -c1-16) missions $(cd "$out" && cat m*.plan | sha256sum | cut -c1-16)"
        else
            sum="exit$? $(head -c 120 "$out/err" | tr '\n' ' ')"
        fi
        echo "$mode $name $sum"
    done
done

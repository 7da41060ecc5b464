#!/usr/bin/env bash
# Downloads the detector models listed in models/manifest.json into a models directory and
# verifies every file's sha256, so stillslam never loads a truncated or altered model.
#
#   scripts/download_models.sh [--models-dir DIR] [--manifest FILE] [MODEL ...]
#
# DIR defaults to $STILLSLAM_MODELS_DIR, else <repo>/models/cache (where stillslam looks first
# when neither --models-dir nor $STILLSLAM_MODELS_DIR is given). Without MODEL names every
# downloadable model is fetched. Files already present with the right sha256 are kept.
# Models marked user_supplied (Ultralytics exports) are listed with how to make them.
# Needs curl or wget, sha256sum or shasum, and jq or python3 to read the manifest.
# Exit status: 0 when every requested file is in place and verified, 1 otherwise, 2 on usage.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
manifest="$root/models/manifest.json"
models_dir="${STILLSLAM_MODELS_DIR:-$root/models/cache}"
wanted=()

usage() { sed -n '2,13p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }

while [[ $# -gt 0 ]]; do
  case "$1" in
    --models-dir) models_dir="${2:?--models-dir needs a directory}"; shift 2 ;;
    --manifest) manifest="${2:?--manifest needs a file}"; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    -*) echo "download_models.sh: unknown option '$1'" >&2; usage >&2; exit 2 ;;
    *) wanted+=("$1"); shift ;;
  esac
done

die() { echo "download_models.sh: $*" >&2; exit 1; }

[[ -r "$manifest" ]] || die "cannot read the manifest $manifest"

# One line per file, fields split by the unit separator 0x1f (tabs would collapse empty
# fields under IFS): model, user_supplied, file name, sha256, url, base64 content.
manifest_rows() {
  if command -v jq >/dev/null 2>&1; then
    jq -r '.models[] | . as $m | .files[] |
      [$m.name, ($m.user_supplied // false | tostring), .name, (.sha256 // ""), (.url // ""),
       ((.content // "") | @base64)] | join("\u001f")' "$manifest"
  elif command -v python3 >/dev/null 2>&1; then
    python3 - "$manifest" <<'PY'
import base64, json, sys
for m in json.load(open(sys.argv[1]))["models"]:
    for f in m["files"]:
        print("\x1f".join([m["name"], str(m.get("user_supplied", False)).lower(), f["name"],
                         f.get("sha256", ""), f.get("url", ""),
                         base64.b64encode(f.get("content", "").encode()).decode()]))
PY
  else
    die "needs jq or python3 to read $manifest"
  fi
}

sha256_of() {
  if command -v sha256sum >/dev/null 2>&1; then
    sha256sum "$1" | cut -d' ' -f1
  elif command -v shasum >/dev/null 2>&1; then
    shasum -a 256 "$1" | cut -d' ' -f1
  else
    die "needs sha256sum or shasum to verify downloads"
  fi
}

fetch() {  # url destination
  if command -v curl >/dev/null 2>&1; then
    curl --fail --silent --show-error --location --retry 1 --connect-timeout 20 -o "$2" "$1"
  elif command -v wget >/dev/null 2>&1; then
    wget --quiet --tries=3 --timeout=20 -O "$2" "$1"
  else
    die "needs curl or wget to download models"
  fi
}

is_wanted() {
  [[ ${#wanted[@]} -eq 0 ]] && return 0
  local name
  for name in "${wanted[@]}"; do [[ "$name" == "$1" ]] && return 0; done
  return 1
}

rows="$(manifest_rows)" || die "cannot parse $manifest"
for name in "${wanted[@]}"; do
  cut -d$'\x1f' -f1 <<<"$rows" | grep -qxF "$name" || die "no model '$name' in $manifest"
done

mkdir -p "$models_dir" || die "cannot create the models directory $models_dir"
failures=0
ok=0
while IFS=$'\x1f' read -r model user_supplied file sha256 url content; do
  is_wanted "$model" || continue
  target="$models_dir/$model/$file"
  if [[ "$user_supplied" == "true" && -z "$url" ]]; then
    if [[ ! -f "$target" ]]; then
      echo "skip  $model/$file: user-supplied (export it yourself; see 'upstream' in the manifest)"
    fi
    continue
  fi
  if [[ -f "$target" && -n "$sha256" && "$(sha256_of "$target")" == "$sha256" ]]; then
    echo "ok    $model/$file (already there)"
    ok=$((ok + 1))
    continue
  fi
  mkdir -p "$models_dir/$model"
  partial="$target.partial"
  if [[ -n "$content" ]]; then
    base64 -d <<<"$content" >"$partial"
  elif [[ -n "$url" ]]; then
    echo "get   $model/$file <- $url"
    if ! fetch "$url" "$partial"; then
      rm -f "$partial"
      echo "FAIL  $model/$file: download failed from $url (no network? try again, or copy the file into $models_dir/$model/)" >&2
      failures=$((failures + 1))
      continue
    fi
  else
    echo "FAIL  $model/$file: the manifest gives neither a url nor the content" >&2
    failures=$((failures + 1))
    continue
  fi
  actual="$(sha256_of "$partial")"
  if [[ -n "$sha256" && "$actual" != "$sha256" ]]; then
    rm -f "$partial"
    echo "FAIL  $model/$file: sha256 mismatch (got $actual, expected $sha256); not installed" >&2
    failures=$((failures + 1))
    continue
  fi
  mv -f "$partial" "$target"
  echo "ok    $model/$file"
  ok=$((ok + 1))
done <<<"$rows"

if [[ $failures -gt 0 ]]; then
  echo "download_models.sh: $failures file(s) missing or wrong, $ok verified, in $models_dir" >&2
  exit 1
fi
echo "download_models.sh: $ok file(s) verified in $models_dir"

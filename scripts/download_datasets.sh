#!/usr/bin/env bash
# Downloads public RGB-D / stereo datasets from their official sites into folders `stillslam run`
# reads unchanged (TUM layout with orbslam_settings.yaml; EuRoC's mav0/ with orbslam_settings.yaml).
#
#   scripts/download_datasets.sh [--dir DIR] [--manifest FILE] [--archive FILE] NAME|GROUP ...
#   scripts/download_datasets.sh --list
#   scripts/download_datasets.sh [--dir DIR] --verify NAME ...
#
# NAME is a line of scripts/datasets.tsv (fr1_desk, fr3_walking_xyz, bonn_crowd, V1_01_easy, ...);
# GROUP is tum (every TUM sequence listed), tum-dynamic (fr3 sitting_* and walking_*), bonn, euroc
# or all. DIR defaults to $STILLSLAM_DATA_DIR, else ./datasets. --archive FILE installs one NAME
# from an archive already on disk (e.g. EuRoC fetched by hand from ETH's research collection).
#
# Checksums: none of the three sites publishes one, so the first download's sha256 is recorded in
# DIR/SHA256SUMS and every later download, --archive and --verify is checked against it (a sha256
# column in the manifest, when filled in, is checked instead). Archives are tested before they
# are unpacked, the unpacked folder's layout is checked (lists, images, ground truth), and it is
# moved into place only when complete: DIR/NAME is either absent or whole.
# Needs curl or wget, tar, sha256sum or shasum, and unzip or python3 (Bonn and EuRoC are zips).
# Exit status: 0 when every requested dataset is in place and verified, 1 otherwise, 2 on usage.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
manifest="$root/scripts/datasets.tsv"
data_dir="${STILLSLAM_DATA_DIR:-$PWD/datasets}"
archive=""
mode=download
wanted=()

usage() { sed -n '2,20p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }
die() { echo "download_datasets.sh: $*" >&2; exit 1; }

while [[ $# -gt 0 ]]; do
  case "$1" in
    --dir) data_dir="${2:?--dir needs a directory}"; shift 2 ;;
    --manifest) manifest="${2:?--manifest needs a file}"; shift 2 ;;
    --archive) archive="${2:?--archive needs a file}"; shift 2 ;;
    --list) mode=list; shift ;;
    --verify) mode=verify; shift ;;
    -h|--help) usage; exit 0 ;;
    -*) echo "download_datasets.sh: unknown option '$1'" >&2; usage >&2; exit 2 ;;
    *) wanted+=("$1"); shift ;;
  esac
done

[[ -r "$manifest" ]] || die "cannot read the manifest $manifest"
declare -A profile_of url_of sha_of
names=()
while IFS=$'\t' read -r name profile url sha || [[ -n "${name:-}" ]]; do
  [[ -z "$name" || "$name" == \#* ]] && continue
  [[ -n "${url:-}" ]] || die "$manifest: the line of '$name' has no url (name, profile, url, sha256)"
  names+=("$name")
  profile_of[$name]="$profile"
  url_of[$name]="$url"
  sha_of[$name]="${sha:--}"
done <"$manifest"

if [[ "$mode" == list ]]; then
  for name in "${names[@]}"; do printf '%-44s %-6s %s\n' "$name" "${profile_of[$name]}" "${url_of[$name]}"; done
  exit 0
fi
[[ ${#wanted[@]} -gt 0 ]] || { usage >&2; exit 2; }

# Groups expand to manifest names; anything else must be a name.
selected=()
for want in "${wanted[@]}"; do
  case "$want" in
    all) selected+=("${names[@]}") ;;
    tum) for n in "${names[@]}"; do [[ "$n" == fr[123]_* ]] && selected+=("$n"); done ;;
    tum-dynamic) for n in "${names[@]}"; do [[ "$n" == fr3_sitting_* || "$n" == fr3_walking_* ]] && selected+=("$n"); done ;;
    bonn) for n in "${names[@]}"; do [[ "$n" == bonn_* ]] && selected+=("$n"); done ;;
    euroc) for n in "${names[@]}"; do [[ "${profile_of[$n]}" == euroc ]] && selected+=("$n"); done ;;
    *) [[ -n "${url_of[$want]:-}" ]] || { echo "download_datasets.sh: unknown dataset '$want' (see --list)" >&2; exit 2; }
       selected+=("$want") ;;
  esac
done
if [[ -n "$archive" && ${#selected[@]} -ne 1 ]]; then
  echo "download_datasets.sh: --archive installs exactly one dataset; name it" >&2
  exit 2
fi

sha256_of() {
  if command -v sha256sum >/dev/null 2>&1; then sha256sum "$1" | cut -d' ' -f1
  elif command -v shasum >/dev/null 2>&1; then shasum -a 256 "$1" | cut -d' ' -f1
  else die "needs sha256sum or shasum to verify downloads"; fi
}

fetch() {  # url destination: resumes a partial download
  if command -v curl >/dev/null 2>&1; then
    curl --fail --silent --show-error --location --retry 2 --connect-timeout 20 -C - -o "$2" "$1"
  elif command -v wget >/dev/null 2>&1; then
    wget --quiet --tries=3 --timeout=20 --continue -O "$2" "$1"
  else
    die "needs curl or wget to download datasets"
  fi
}

# The checksum an archive must have: the manifest's, else the one recorded at the first download.
expected_sha() {  # name archive-file-name
  if [[ "${sha_of[$1]}" != - ]]; then echo "${sha_of[$1]}"; return; fi
  [[ -f "$data_dir/SHA256SUMS" ]] && awk -v f="$2" '$2 == f { print $1 }' "$data_dir/SHA256SUMS" | tail -n 1
  return 0
}

record_sha() {  # sha archive-file-name
  local sums="$data_dir/SHA256SUMS"
  { [[ -f "$sums" ]] && awk -v f="$2" '$2 != f' "$sums"; echo "$1  $2"; } >"$sums.tmp"
  mv "$sums.tmp" "$sums"
}

unpack() {  # archive destination
  case "$1" in
    *.tgz|*.tar.gz)
      gzip -t "$1" 2>/dev/null || return 1
      tar -xzf "$1" -C "$2" --no-same-owner ;;
    *.zip)
      if command -v unzip >/dev/null 2>&1; then
        unzip -tqq "$1" >/dev/null 2>&1 || return 1
        unzip -qq "$1" -d "$2"
      else
        python3 - "$1" "$2" <<'PY' || return 1
import sys, zipfile
with zipfile.ZipFile(sys.argv[1]) as z:
    if z.testzip() is not None:
        sys.exit(1)
    z.extractall(sys.argv[2])
PY
      fi ;;
    *) return 1 ;;
  esac
}

# The sequence folder inside an unpacked archive: the one holding rgb.txt (TUM, Bonn) or mav0/
# (EuRoC, whose zips hold mav0/ at the top).
sequence_folder() {  # unpacked profile
  local hit
  if [[ "$2" == euroc ]]; then
    hit="$(find "$1" -maxdepth 2 -type d -name mav0 -not -path '*/__MACOSX/*' | head -n 1)"
    [[ -n "$hit" ]] && dirname "$hit"
  else
    hit="$(find "$1" -maxdepth 2 -type f -name rgb.txt | head -n 1)"
    [[ -n "$hit" ]] && dirname "$hit"
  fi
  return 0
}

# Every image a list names exists: a truncated archive fails here, not in the middle of a run.
check_list() {  # folder list-file
  local missing
  [[ -f "$1/$2" ]] || { echo "$2 is missing"; return 1; }
  missing="$(awk '!/^#/ && NF >= 2 { print $2 }' "$1/$2" | while read -r f; do [[ -f "$1/$f" ]] || echo "$f"; done | head -n 3)"
  [[ -z "$missing" ]] || { echo "$2 names images that are not there: $missing"; return 1; }
}

check_layout() {  # folder profile: prints the problem, returns 1 on one
  local folder="$1"
  if [[ "$2" == euroc ]]; then
    local cam
    for cam in cam0 cam1; do
      [[ -f "$folder/mav0/$cam/sensor.yaml" ]] || { echo "mav0/$cam/sensor.yaml is missing"; return 1; }
      [[ -f "$folder/mav0/$cam/data.csv" ]] || { echo "mav0/$cam/data.csv is missing"; return 1; }
      local missing
      missing="$(awk -F, '!/^#/ && NF >= 2 { gsub(/[\r ]/, "", $2); print $2 }' "$folder/mav0/$cam/data.csv" |
        while read -r f; do [[ -f "$folder/mav0/$cam/data/$f" ]] || echo "$f"; done | head -n 3)"
      [[ -z "$missing" ]] || { echo "mav0/$cam/data.csv names images that are not there: $missing"; return 1; }
    done
  else
    check_list "$folder" rgb.txt || return 1
    check_list "$folder" depth.txt || return 1
    [[ -f "$folder/groundtruth.txt" ]] || { echo "groundtruth.txt is missing"; return 1; }
  fi
}

# ORB-SLAM2 settings for the camera: TUM's published calibrations (as in ORB-SLAM2's TUM1-3.yaml;
# fr2's depth factor 5208 as there), Bonn's published calibration (images not undistorted), and
# for EuRoC the archive's own cam0 intrinsics and the cam0-cam1 baseline from its sensor.yaml files.
write_settings() {  # folder profile
  local folder="$1" out="$1/orbslam_settings.yaml"
  local fx fy cx cy k1 k2 p1 p2 k3 factor="5000.0" what
  case "$2" in
    tum1) fx=517.306408 fy=516.469215 cx=318.643040 cy=255.313989
          k1=0.262383 k2=-0.953104 p1=-0.005358 p2=0.002628 k3=1.163314 what="TUM RGB-D freiburg1 (Kinect)" ;;
    tum2) fx=520.908620 fy=521.007327 cx=325.141442 cy=249.701764
          k1=0.231222 k2=-0.784899 p1=-0.003257 p2=-0.000105 k3=0.917205 factor=5208.0
          what="TUM RGB-D freiburg2 (Kinect)" ;;
    tum3) fx=535.4 fy=539.2 cx=320.1 cy=247.6 k1=0.0 k2=0.0 p1=0.0 p2=0.0 k3=0.0
          what="TUM RGB-D freiburg3 (Asus Xtion, images undistorted by the factory calibration)" ;;
    bonn) fx=542.822841 fy=542.576870 cx=315.593520 cy=237.756098
          k1=0.039903 k2=-0.099343 p1=-0.000730 p2=-0.000144 k3=0.0
          what="Bonn RGB-D Dynamic (Asus Xtion; images not undistorted)" ;;
    euroc)
      command -v python3 >/dev/null 2>&1 || { echo "python3 is needed to read EuRoC's sensor.yaml"; return 1; }
      python3 - "$folder/mav0" >"$out.tmp" <<'PY' || { rm -f "$out.tmp"; echo "cannot read mav0/cam0, cam1 sensor.yaml"; return 1; }
import re, sys
def numbers(text, key, count):
    m = re.search(key + r"\s*:\s*\[([^\]]*)\]", text, re.S)
    values = [float(v) for v in re.split(r"[,\s]+", m.group(1).strip()) if v]
    if len(values) < count:
        raise SystemExit(1)
    return values
def body_from_camera(text):
    m = re.search(r"T_BS\s*:.*?data\s*:\s*\[([^\]]*)\]", text, re.S)
    v = [float(x) for x in re.split(r"[,\s]+", m.group(1).strip()) if x]
    return [v[0:4], v[4:8], v[8:12]]
cam0, cam1 = (open(f"{sys.argv[1]}/{c}/sensor.yaml").read() for c in ("cam0", "cam1"))
fu, fv, cu, cv = numbers(cam0, "intrinsics", 4)
d = numbers(cam0, "distortion_coefficients", 4)
w, h = numbers(cam0, "resolution", 2)
t0, t1 = body_from_camera(cam0), body_from_camera(cam1)
baseline = sum((t0[i][3] - t1[i][3]) ** 2 for i in range(3)) ** 0.5
print("%YAML:1.0")
print("# EuRoC MAV cam0 (left) from the sequence's own mav0/cam0/sensor.yaml; Camera.bf from the")
print("# cam0-cam1 distance in the two sensor.yaml T_BS. The images are not rectified.")
for key, value in (("fx", fu), ("fy", fv), ("cx", cu), ("cy", cv), ("k1", d[0]), ("k2", d[1]),
                   ("p1", d[2]), ("p2", d[3])):
    print(f"Camera.{key}: {value:.9g}")
print(f"Camera.width: {int(w)}\nCamera.height: {int(h)}\nCamera.fps: 20.0")
print(f"Camera.bf: {fu * baseline:.9g}\nCamera.RGB: 1\nThDepth: 35.0")
print("ORBextractor.nFeatures: 1200\nORBextractor.scaleFactor: 1.2\nORBextractor.nLevels: 8")
print("ORBextractor.iniThFAST: 20\nORBextractor.minThFAST: 7")
PY
      mv "$out.tmp" "$out"
      return 0 ;;
    *) echo "unknown camera profile '$2' in the manifest"; return 1 ;;
  esac
  cat >"$out.tmp" <<EOF
%YAML:1.0
# $what: the published calibration, in the ORB-SLAM2 settings format.
Camera.fx: $fx
Camera.fy: $fy
Camera.cx: $cx
Camera.cy: $cy
Camera.k1: $k1
Camera.k2: $k2
Camera.p1: $p1
Camera.p2: $p2
Camera.k3: $k3
Camera.width: 640
Camera.height: 480
Camera.fps: 30.0
Camera.bf: 40.0
Camera.RGB: 1
ThDepth: 40.0
DepthMapFactor: $factor
ORBextractor.nFeatures: 1000
ORBextractor.scaleFactor: 1.2
ORBextractor.nLevels: 8
ORBextractor.iniThFAST: 20
ORBextractor.minThFAST: 7
EOF
  mv "$out.tmp" "$out"
}

# Checks an archive against its expected checksum, recording it when none is known yet.
verify_archive() {  # name file
  local file_name expected actual
  file_name="$(basename "${url_of[$1]}")"
  expected="$(expected_sha "$1" "$file_name")"
  actual="$(sha256_of "$2")"
  if [[ -z "$expected" ]]; then
    record_sha "$actual" "$file_name"
    echo "  $file_name: sha256 $actual recorded in $data_dir/SHA256SUMS (the site publishes none; later downloads are checked against it)"
  elif [[ "$expected" != "$actual" ]]; then
    echo "download_datasets.sh: $1: sha256 mismatch for $2: expected $expected, got $actual" >&2
    return 1
  fi
}

install_one() {  # name
  local name="$1" profile="${profile_of[$1]}" url="${url_of[$1]}"
  local target="$data_dir/$name" file_name downloads work problem folder
  if [[ -f "$target/.stillslam-dataset" ]]; then
    echo "$name: already there ($target)"
    return 0
  fi
  file_name="$(basename "$url")"
  downloads="$data_dir/.downloads"
  mkdir -p "$downloads"
  local source_file="$downloads/$file_name"
  if [[ -n "$archive" ]]; then
    [[ -f "$archive" ]] || { echo "download_datasets.sh: $name: the archive $archive does not exist" >&2; return 1; }
    source_file="$archive"
    echo "$name: from $archive"
  elif [[ ! -f "$source_file" ]]; then
    echo "$name: downloading $url"
    if ! fetch "$url" "$source_file.partial"; then
      echo "download_datasets.sh: $name: download failed from $url (kept $source_file.partial to resume;" \
        "for EuRoC, fetch the zip by hand and pass --archive FILE)" >&2
      return 1
    fi
    mv "$source_file.partial" "$source_file"
  fi
  verify_archive "$name" "$source_file" || { [[ -z "$archive" ]] && rm -f "$source_file"; return 1; }
  work="$(mktemp -d "$data_dir/.unpack-$name.XXXXXX")"
  if ! unpack "$source_file" "$work"; then
    rm -rf "$work"
    echo "download_datasets.sh: $name: $source_file is not a complete ${file_name##*.} archive" >&2
    return 1
  fi
  folder="$(sequence_folder "$work" "$profile")"
  if [[ -z "$folder" ]]; then
    rm -rf "$work"
    echo "download_datasets.sh: $name: $source_file holds no $([[ $profile == euroc ]] && echo mav0/ || echo rgb.txt) sequence" >&2
    return 1
  fi
  if ! problem="$(check_layout "$folder" "$profile" && write_settings "$folder" "$profile")"; then
    rm -rf "$work"
    echo "download_datasets.sh: $name: $source_file: $problem" >&2
    return 1
  fi
  printf 'name %s\nurl %s\narchive %s\nsha256 %s\n' "$name" "$url" "$file_name" \
    "$(sha256_of "$source_file")" >"$folder/.stillslam-dataset"
  rm -rf "$target"
  mv "$folder" "$target" || { rm -rf "$work"; echo "download_datasets.sh: $name: cannot move it to $target" >&2; return 1; }
  rm -rf "$work"
  [[ -z "$archive" ]] && rm -f "$source_file"
  echo "$name: ready in $target (stillslam run --dataset $target --out RUN)"
}

# --verify: the installed folder's layout, and the archive it came from against SHA256SUMS.
verify_one() {  # name
  local target="$data_dir/$1" problem recorded expected
  [[ -f "$target/.stillslam-dataset" ]] || { echo "download_datasets.sh: $1: not installed in $data_dir" >&2; return 1; }
  if ! problem="$(check_layout "$target" "${profile_of[$1]}")"; then
    echo "download_datasets.sh: $1: $target: $problem" >&2
    return 1
  fi
  recorded="$(awk '$1 == "sha256" { print $2 }' "$target/.stillslam-dataset")"
  expected="$(expected_sha "$1" "$(basename "${url_of[$1]}")")"
  if [[ -n "$expected" && "$expected" != "$recorded" ]]; then
    echo "download_datasets.sh: $1: installed from an archive with sha256 $recorded, expected $expected" >&2
    return 1
  fi
  echo "$1: verified ($target)"
}

mkdir -p "$data_dir"
failed=0
for name in "${selected[@]}"; do
  if [[ "$mode" == verify ]]; then verify_one "$name" || failed=1
  else install_one "$name" || failed=1; fi
done
exit "$failed"

#!/usr/bin/env bash
# Runs one of the README's commands as a newcomer would: in a minimal Debian 12 root (debootstrap
# minbase plus git), on a fresh clone of this checkout's HEAD, without ../shared and without the
# models unless --shared is given. Needs root and debootstrap (apt-get install debootstrap) and
# Debian's archive; the root is made once and reused, each run clones afresh.
#
#   scripts/fresh_debian.sh [--root DIR] [--shared] [--name NAME] [-- COMMAND...]
#
#   --root DIR   the Debian root (default /var/tmp/stillslam-fresh-debian; made when missing)
#   --shared     bind ../shared read-only beside the clone, as CI has it
#   --name NAME  the clone's folder under /root in the root (default: run-<time>): a second run
#                with another name on the same root has a warm compiler cache, as CI's next run
#   COMMAND      what to run in the clone (default: ./scripts/demo.sh)
#
# Prints the command's output and its wall time; exits with its status.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

root=/var/tmp/stillslam-fresh-debian
shared=0
name="run-$(date -u +%Y%m%dT%H%M%S)"
command=(./scripts/demo.sh)
while [ $# -gt 0 ]; do
  case "$1" in
    --root) root="$2"; shift 2 ;;
    --shared) shared=1; shift ;;
    --name) name="$2"; shift 2 ;;
    --) shift; [ $# -gt 0 ] && command=("$@"); break ;;
    *) echo "fresh_debian: unknown option $1 (see the header of $0)" >&2; exit 2 ;;
  esac
done
if [ "$(id -u)" -ne 0 ]; then
  echo "fresh_debian: needs root (debootstrap, chroot, bind mounts)" >&2
  exit 2
fi
command -v debootstrap >/dev/null || { echo "fresh_debian: needs debootstrap" >&2; exit 2; }

if [ ! -x "$root/usr/bin/git" ]; then
  echo "fresh_debian: making a minimal Debian 12 root in $root"
  debootstrap --variant=minbase --include=git,ca-certificates bookworm "$root" \
    http://deb.debian.org/debian
  cat >"$root/etc/apt/sources.list" <<'EOF'
deb http://deb.debian.org/debian bookworm main
deb http://deb.debian.org/debian bookworm-updates main
deb http://deb.debian.org/debian-security bookworm-security main
EOF
fi
cp /etc/resolv.conf "$root/etc/resolv.conf"

work="/root/$name"
mounted=()
cleanup() {
  for ((i = ${#mounted[@]} - 1; i >= 0; i--)); do umount "${mounted[$i]}" 2>/dev/null || true; done
}
trap cleanup EXIT
for d in proc sys dev dev/pts dev/shm; do
  if ! mountpoint -q "$root/$d"; then
    mount --bind "/$d" "$root/$d"
    mounted+=("$root/$d")
  fi
done
rm -rf "${root:?}$work"
mkdir -p "$root$work"
git clone -q "$here" "$root$work/stillslam"
if [ "$shared" -eq 1 ]; then
  mkdir -p "$root$work/shared"
  mount --bind "$here/../shared" "$root$work/shared"
  mount -o remount,ro,bind "$root$work/shared"
  mounted+=("$root$work/shared")
fi

echo "fresh_debian: $(git -C "$here" log --oneline -1 | cut -c1-72) in $root$work, running ${command[*]}"
start=$(date +%s)
status=0
chroot "$root" /usr/bin/env -i HOME=/root TERM=dumb \
  PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
  bash -c 'cd "$1/stillslam" && shift && exec "$@"' _ "$work" "${command[@]}" || status=$?
echo "fresh_debian: ${command[*]} exited $status after $(($(date +%s) - start)) s"
exit "$status"

#!/usr/bin/env bash
# The README's fresh-machine claim, checked: a brand-new minimal Debian 12 (debootstrap
# minbase, with the security and updates suites a real install has), `apt-get install
# make`, then exactly the README's two commands in a clone of this checkout's HEAD:
#
#     make deps && make demo
#     make test
#
# Prints the wall time of each and writes them to $OUT (default /tmp/freshMachine.times).
# Not run by `make test`: it needs root, network to Debian's mirrors, about 4 GB of disk
# and, on 2 cores, about 40 minutes.
#
# Usage: sudo tests/freshMachine.sh [CHROOT_DIR]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
root=${1:-/tmp/spindrift-fresh}
out=${OUT:-/tmp/freshMachine.times}
mirror=http://deb.debian.org/debian

[ "$(id -u)" = 0 ] || { echo "freshMachine.sh: run as root (debootstrap, chroot)" >&2; exit 2; }
command -v debootstrap >/dev/null || apt-get install -y -qq debootstrap >/dev/null

cleanup() {
    for m in dev/pts dev proc sys; do umount -l "$root/$m" 2>/dev/null || true; done
}
trap cleanup EXIT

if [ -e "$root" ]; then
    echo "freshMachine.sh: $root exists; remove it first for a fresh machine" >&2
    exit 2
fi
t0=$(date +%s)
debootstrap --variant=minbase bookworm "$root" "$mirror" >/dev/null
cat > "$root/etc/apt/sources.list" <<LIST
deb $mirror bookworm main
deb $mirror bookworm-updates main
deb http://deb.debian.org/debian-security bookworm-security main
LIST
for m in proc sys dev dev/pts; do mount --bind "/$m" "$root/$m"; done
cp /etc/resolv.conf "$root/etc/resolv.conf"
git clone -q "$here" "$root/root/spindrift"
t1=$(date +%s)

in_chroot() {
    chroot "$root" /usr/bin/env -i HOME=/root PATH=/usr/sbin:/usr/bin:/sbin:/bin \
        TERM=dumb bash -c "$1"
}
in_chroot 'apt-get update -qq && apt-get install -y -qq make >/dev/null'
t2=$(date +%s)
in_chroot 'cd /root/spindrift && make deps && make demo' > "$root/root/demo.log" 2>&1 || {
    tail -40 "$root/root/demo.log"; echo "freshMachine.sh: make deps && make demo FAILED"; exit 1; }
t3=$(date +%s)
in_chroot 'cd /root/spindrift && make test' > "$root/root/test.log" 2>&1 || {
    tail -60 "$root/root/test.log"; echo "freshMachine.sh: make test FAILED"; exit 1; }
t4=$(date +%s)

tail -5 "$root/root/test.log"
{
    echo "debootstrap minbase and clone: $((t1 - t0)) s"
    echo "apt-get install make: $((t2 - t1)) s"
    echo "make deps && make demo: $((t3 - t2)) s"
    echo "make test: $((t4 - t3)) s"
    echo "libexpat1 $(in_chroot "dpkg-query -W -f='\${Version}' libexpat1"), paraview $(in_chroot "dpkg-query -W -f='\${Version}' paraview")"
    echo "cores: $(nproc)"
} | tee "$out"

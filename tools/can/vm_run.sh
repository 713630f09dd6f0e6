#!/usr/bin/env bash
# Runs CMD... where a SocketCAN interface vcan0 is up, and hands back its
# stdout, stderr and exit code.
#
# Where the host kernel has vcan (a Linux laptop: `modprobe vcan`) and we may
# create interfaces, CMD runs directly on the host. Otherwise (no CONFIG_CAN in
# the host kernel) CMD runs inside a guest Linux kernel: Debian's installed
# kernel from /boot, booted by virtme-ng under QEMU's software emulation (TCG,
# since KVM guests hang here), with the host's files visible over 9p and the
# worktree writable.
#
#   tools/can/vm_run.sh [--vm|--host] CMD...
#   CM_VM_TIMEOUT_S  limit for the whole guest run (default 1200: the CAN suite took
#                    322 s at load 8-12 before its handshake and chaos tests; 2x and more
#                    left for them and for a busier machine, firmware/can/README.md)
#   CM_VM_KERNEL     kernel image to boot (default: the newest /boot/vmlinuz-*)
#   CM_VM_KVER       its release, naming /lib/modules/RELEASE (default: from the
#                    file name vmlinuz-RELEASE)
#   CM_VM_MEMORY     guest memory (default 1G)
#
# Speed-ups: the kernel is decompressed once into build/vm/ (xz under TCG costs
# about 8 s per boot) and modules the guest does not need are blacklisted
# (kvm alone costs 3-5 s). Boot once per suite: Python starts slowly over 9p.
set -uo pipefail

root=$(cd "$(dirname "$0")/../.." && pwd)
mode=auto
case "${1:-}" in
--vm) mode=vm; shift ;;
--host) mode=host; shift ;;
--) shift ;;
esac
[ $# -ge 1 ] || { echo "usage: tools/can/vm_run.sh [--vm|--host] CMD..." >&2; exit 2; }

cmd=$(printf '%q ' "$@")

# The part that runs where vcan exists (host or guest).
setup_vcan='
if ! ip link show vcan0 >/dev/null 2>&1; then
    ip link add dev vcan0 type vcan || { echo "vm_run: cannot create vcan0" >&2; exit 97; }
fi
ip link set vcan0 up || { echo "vm_run: cannot bring vcan0 up" >&2; exit 97; }
'

host_has_vcan() {
    ip link show vcan0 >/dev/null 2>&1 && return 0
    [ "$(id -u)" -eq 0 ] || return 1
    modprobe -q vcan 2>/dev/null || true
    ip link add dev vcan0 type vcan 2>/dev/null
}

if [ "$mode" = host ] || { [ "$mode" = auto ] && host_has_vcan; }; then
    echo "vm_run: running on the host kernel $(uname -r) (it has vcan)" >&2
    bash -c "$setup_vcan" || exit $?
    cd "$root" && exec "$@"
fi

# ---- guest kernel ------------------------------------------------------------
venv_bin="$root/.venv/bin"
[ -x "$venv_bin/vng" ] || { echo "vm_run: $venv_bin/vng missing: run 'make bootstrap'" >&2; exit 2; }
kernel=${CM_VM_KERNEL:-$(ls -1 /boot/vmlinuz-* 2>/dev/null | sort -V | tail -n 1)}
[ -r "$kernel" ] || { echo "vm_run: no guest kernel in /boot (install linux-image-amd64)" >&2; exit 2; }
# The kernel release names its modules directory: CM_VM_KVER, else the image's
# file name (vmlinuz-RELEASE or vmlinux-RELEASE).
case "${kernel##*/}" in
vmlinuz-* | vmlinux-*) kver_guess=${kernel##*/vmlinu?-} ;;
*) kver_guess= ;;
esac
kver=${CM_VM_KVER:-$kver_guess}
[ -n "$kver" ] || { echo "vm_run: cannot tell the release of $kernel: set CM_VM_KVER" >&2; exit 2; }
[ -d "/lib/modules/$kver/kernel/drivers/net/can" ] ||
    { echo "vm_run: /lib/modules/$kver has no CAN modules (set CM_VM_KVER?)" >&2; exit 2; }
# virtme-ng's init needs a static busybox. ldd fails on a static executable
# (and needs nothing beyond libc-bin, unlike file(1)).
bb=$(command -v busybox || true)
[ -n "$bb" ] && ! LC_ALL=C ldd "$bb" >/dev/null 2>&1 ||
    { echo "vm_run: virtme-ng needs a static busybox (apt-get install busybox-static)" >&2; exit 2; }

vmdir="$root/build/vm"
mkdir -p "$vmdir"
# Decompressed kernel (an ELF vmlinux, booted through its PVH entry), cached.
# A kernel without an xz payload (another compression, or already an ELF) is
# booted as is: slower to boot under TCG, but it works.
vmlinux="$vmdir/vmlinux-$kver"
boot_image=$vmlinux
if [ ! -s "$vmlinux" ] || [ "$kernel" -nt "$vmlinux" ]; then
    tmp=$(mktemp "$vmdir/vmlinux.XXXXXX") || exit 2
    "$venv_bin/python" - "$kernel" "$tmp" <<'EOF'
import lzma, sys
data = open(sys.argv[1], "rb").read()
off = data.find(b"\xfd7zXZ\x00")
if off < 0:
    sys.exit(3)  # not xz: boot the image as is
elf = lzma.LZMADecompressor().decompress(data[off:])
if elf[:4] != b"\x7fELF":
    sys.exit(3)
open(sys.argv[2], "wb").write(elf)
EOF
    drc=$?
    if [ $drc -eq 0 ]; then
        mv "$tmp" "$vmlinux"
    else
        rm -f "$tmp"
        [ $drc -eq 3 ] || { echo "vm_run: cannot decompress $kernel" >&2; exit 2; }
        echo "vm_run: $kernel has no xz-compressed ELF payload: booting it as is" >&2
        boot_image=$kernel
    fi
fi

# Modules udev would load for the emulated q35 machine that CAN tests never use.
blacklist=kvm,kvm_intel,kvm_amd,irqbypass,crct10dif_pclmul,crc32_pclmul,crc32c_intel
blacklist+=,ghash_clmulni_intel,sha512_ssse3,sha256_ssse3,sha1_ssse3,aesni_intel,sr_mod,cdrom,sg
blacklist+=,ahci,libahci,libata,iTCO_wdt,intel_pmc_bxt,iTCO_vendor_support,psmouse,evdev
blacklist+=,i2c_i801,pcspkr,serio_raw,i6300esb,lpc_ich,button,qemu_fw_cfg,drm,bochs,joydev
blacklist+=,intel_rapl_msr,intel_rapl_common,snd,soundcore,floppy,parport_pc,ppdev,mousedev

# The host's programs, libraries and venv, read-only a second time over 9p, but
# with the guest's page cache (cache=loose): virtme-ng mounts the root with
# none, so every Python start and import reads each file again from the host
# through QEMU (python -c 'import pytest' about 2x slower). These files do not
# change while the guest runs: the build is done before it starts.
venv_real=$(cd "$root/.venv" && pwd -P) || exit 2
cache_mnt=/run/cm-hostcache
mount_cached="mkdir -p $cache_mnt
if mount -t 9p -o version=9p2000.L,trans=virtio,access=any,msize=524288,cache=loose,ro cmhostcache $cache_mnt; then
    for d in $(printf '%q ' /usr "$venv_real" "$root/build/bin"); do"'
        mount --bind "'"$cache_mnt"'$d" "$d" || echo "vm_run: $d stays uncached" >&2
    done
else
    echo "vm_run: no cached mount of the host: reads stay uncached" >&2
fi'

guest=$(mktemp "$vmdir/guest.XXXXXX.sh")
trap 'rm -f "$guest"' EXIT
cat >"$guest" <<EOF
export PATH="$venv_bin:/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin"
export HOME=/tmp PYTHONDONTWRITEBYTECODE=1 CM_IN_GUEST=1
echo "vm_run: guest kernel \$(uname -r) (QEMU TCG, virtme-ng)" >&2
$setup_vcan
$mount_cached
cd "$root" || exit 97
$cmd
EOF

# virtme-ng traps: it calls virtme-run by name (venv bin on PATH); a closed
# stdin crashes it; QEMU reopens stdout/stderr with O_TRUNC, so they must be
# pipes, not files.
export PATH="$venv_bin:$PATH"
timeout --kill-after=10 "${CM_VM_TIMEOUT_S:-1200}" \
    vng --run "$boot_image" --disable-kvm --user root --memory "${CM_VM_MEMORY:-1G}" --cpus 2 \
    --rwdir "$root" --append "module_blacklist=$blacklist" --exec "bash $guest" \
    --qemu-opts="-fsdev local,id=cmhostcache,path=/,security_model=none,readonly=on,multidevs=remap -device virtio-9p-pci,fsdev=cmhostcache,mount_tag=cmhostcache" \
    </dev/null 2> >(cat >&2) | cat
rc=${PIPESTATUS[0]}
case $rc in
124 | 137) echo "vm_run: guest timed out after ${CM_VM_TIMEOUT_S:-1200} s" >&2 ;;
esac
exit "$rc"

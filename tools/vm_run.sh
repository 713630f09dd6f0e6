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
#   tools/vm_run.sh [--vm|--host] CMD...
#   CM_VM_TIMEOUT_S  limit for the whole guest run (default 600)
#   CM_VM_KERNEL     kernel image to boot (default: the newest /boot/vmlinuz-*)
#   CM_VM_MEMORY     guest memory (default 1G)
#
# Speed-ups: the kernel is decompressed once into build/vm/ (xz under TCG costs
# about 8 s per boot) and modules the guest does not need are blacklisted
# (kvm alone costs 3-5 s). Boot once per suite: Python starts slowly over 9p.
set -uo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
mode=auto
case "${1:-}" in
--vm) mode=vm; shift ;;
--host) mode=host; shift ;;
--) shift ;;
esac
[ $# -ge 1 ] || { echo "usage: tools/vm_run.sh [--vm|--host] CMD..." >&2; exit 2; }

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
kver=${kernel##*/vmlinuz-}
[ -d "/lib/modules/$kver/kernel/drivers/net/can" ] ||
    { echo "vm_run: /lib/modules/$kver has no CAN modules" >&2; exit 2; }
command -v busybox >/dev/null && file -L "$(command -v busybox)" | grep -q 'statically linked' ||
    { echo "vm_run: virtme-ng needs a static busybox (apt-get install busybox-static)" >&2; exit 2; }

vmdir="$root/build/vm"
mkdir -p "$vmdir"
# Decompressed kernel (an ELF vmlinux, booted through its PVH entry), cached.
vmlinux="$vmdir/vmlinux-$kver"
if [ ! -s "$vmlinux" ] || [ "$kernel" -nt "$vmlinux" ]; then
    "$venv_bin/python" - "$kernel" "$vmlinux.tmp" <<'EOF' || { echo "vm_run: cannot decompress $kernel" >&2; exit 2; }
import lzma, sys
data = open(sys.argv[1], "rb").read()
off = data.find(b"\xfd7zXZ\x00")
if off < 0:
    sys.exit("no xz payload in " + sys.argv[1])
elf = lzma.LZMADecompressor().decompress(data[off:])
if elf[:4] != b"\x7fELF":
    sys.exit("payload is not an ELF vmlinux")
open(sys.argv[2], "wb").write(elf)
EOF
    mv "$vmlinux.tmp" "$vmlinux"
fi

# Modules udev would load for the emulated q35 machine that CAN tests never use.
blacklist=kvm,kvm_intel,kvm_amd,irqbypass,crct10dif_pclmul,crc32_pclmul,crc32c_intel
blacklist+=,ghash_clmulni_intel,sha512_ssse3,sha256_ssse3,sha1_ssse3,aesni_intel,sr_mod,cdrom,sg
blacklist+=,ahci,libahci,libata,iTCO_wdt,intel_pmc_bxt,iTCO_vendor_support,psmouse,evdev
blacklist+=,i2c_i801,pcspkr,serio_raw,i6300esb,lpc_ich,button,qemu_fw_cfg,drm,bochs,joydev
blacklist+=,intel_rapl_msr,intel_rapl_common,snd,soundcore,floppy,parport_pc,ppdev,mousedev

guest=$(mktemp "$vmdir/guest.XXXXXX.sh")
trap 'rm -f "$guest"' EXIT
cat >"$guest" <<EOF
export PATH="$venv_bin:/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin"
export HOME=/tmp PYTHONDONTWRITEBYTECODE=1 CM_IN_GUEST=1
echo "vm_run: guest kernel \$(uname -r) (QEMU TCG, virtme-ng)" >&2
$setup_vcan
cd "$root" || exit 97
$cmd
EOF

# virtme-ng traps: it calls virtme-run by name (venv bin on PATH); a closed
# stdin crashes it; QEMU reopens stdout/stderr with O_TRUNC, so they must be
# pipes, not files.
export PATH="$venv_bin:$PATH"
timeout --kill-after=10 "${CM_VM_TIMEOUT_S:-600}" \
    vng --run "$vmlinux" --disable-kvm --user root --memory "${CM_VM_MEMORY:-1G}" --cpus 2 \
    --rwdir "$root" --append "module_blacklist=$blacklist" --exec "bash $guest" \
    </dev/null 2> >(cat >&2) | cat
rc=${PIPESTATUS[0]}
case $rc in
124 | 137) echo "vm_run: guest timed out after ${CM_VM_TIMEOUT_S:-600} s" >&2 ;;
esac
exit "$rc"

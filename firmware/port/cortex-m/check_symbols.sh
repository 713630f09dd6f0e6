#!/bin/sh
# Fails if an image links a floating-point helper or the heap:
# __aeabi_f*, __aeabi_d*, __*sf*, __*df*, malloc/free/calloc/realloc, sbrk.
nm=$1 elf=$2
bad=$("$nm" "$elf" | awk '{print $NF}' |
    grep -E '^(__aeabi_[fd].*|__.*(sf|df).*|malloc|free|calloc|realloc|_?sbrk|_sbrk_r)$')
if [ -n "$bad" ]; then
    echo "$elf: forbidden symbols linked:" $bad >&2
    exit 1
fi
echo "$elf: no floating-point helper, no heap"

#!/usr/bin/env python3
"""Fails when a file sits directly in tools/ that is not one of the few that belong there.

tools/ holds its files in sub-folders by job (gen/ generators, check/ checks, docs/ the docs'
numbers, bench/ benchmarks, plot/ figures, can/ the CAN tools, lcm/ LCM logs, run/ runners
and campaigns, studies/ the design studies); at the top stay only the bootstrap and its
package lists, the areas table, the tools' make fragment and their README. A new tool goes into the
sub-folder of its job (a new job gets a sub-folder), so this check names the file.

Usage: check_tools_layout.py [--root DIR]   (exit 1 and one line per file)
"""
import argparse
import os
import sys

ALLOWED = {"README.md", "apt-packages.txt", "areas.mk", "bootstrap.sh", "build.mk", "requirements.txt"}


def stray(root):
    tools = os.path.join(root, "tools")
    return sorted(n for n in os.listdir(tools) if os.path.isfile(os.path.join(tools, n)) and n not in ALLOWED)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--root", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
    args = ap.parse_args()
    bad = stray(os.path.abspath(args.root))
    for n in bad:
        print(f"tools/{n}: directly in tools/: move it into the sub-folder of its job "
              f"(tools/check/check_tools_layout.py lists the few files that stay at the top)")
    if bad:
        return 1
    print(f"check_tools_layout: tools/ holds only {', '.join(sorted(ALLOWED))} and sub-folders")
    return 0


if __name__ == "__main__":
    sys.exit(main())

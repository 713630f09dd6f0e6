#!/usr/bin/env python3
"""check_packages.py: every external command the build, the tests, the benches
and the tools run comes from a Debian package that tools/bootstrap.sh installs
(tools/apt-packages.txt and what those depend on; recommends are not installed)
or from an essential package.

A fresh machine has only what the bootstrap installs, so a command found here
only because someone installed it by hand (GNU time, procps, ...) breaks the
first run there. The commands are found where they are run from: the first
word of each shell command in the scripts and make recipes, and the program of
each subprocess argument list in the Python sources. Commands that are not on
this machine's PATH are the project's own programs or shell functions, and are
not checked. Exit 1, naming file:line and the package, when one is not installed
by the bootstrap.
"""
import os
import re
import shutil
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
# words that are not programs where a command starts
SHELL_WORDS = {"if", "then", "else", "elif", "fi", "for", "while", "until", "do", "done", "case", "esac", "in",
               "function", "select", "time", "!", "{", "}", "[[", "]]", "return", "local", "export", "set",
               "source", "exit", "shift", "read", "cd", "trap", "wait", "eval", "exec", "command", "declare",
               "mapfile", "unset", "builtin", "break", "continue", "printf", "echo", "true", "false", "test",
               "[", "type", "kill", "pwd", "readonly", "let", "ulimit", "umask", "hash", "jobs", "fg", "bg"}
# prefixes whose next word is the program
PREFIXES = {"nice", "env", "sudo", "exec", "command", "nohup", "setsid"}
SPLIT = re.compile(r"\|\||&&|[|;`]|\$\(|\(|\bthen\b|\bdo\b|\belse\b")
# the system's folders only: a program elsewhere (/usr/local, pyenv) is not Debian's
SYSTEM_PATH = "/usr/sbin:/usr/bin:/sbin:/bin"
PY_CALL = re.compile(r"subprocess\.(?:run|Popen|call|check_call|check_output)\(\s*\[\s*[\"']([A-Za-z][\w.+-]*)[\"']")


SKIP_DIRS = {".git", ".venv", "build", "runs", "__pycache__", "corpus", "regress"}


def tracked_files():
    """The project's files (a clone or an unpacked tree: no git needed)."""
    out = []
    for dirpath, dirnames, filenames in os.walk(ROOT):
        dirnames[:] = sorted(d for d in dirnames if d not in SKIP_DIRS)
        out += [os.path.relpath(os.path.join(dirpath, f), ROOT) for f in sorted(filenames)]
    return out


def shell_commands(line):
    """The words in command position of one shell line (after env, time is GNU time)."""
    line = re.sub(r"(^|\s)#.*", "", line)
    line = re.sub(r"'[^']*'|\"[^\"]*\"", "QUOTED", line)  # a | or ; inside quotes starts nothing
    for part in SPLIT.split(line):
        words = part.split()
        if len(words) > 1 and words[0] in ("env", "/usr/bin/env") and words[1] == "time":
            yield "/usr/bin/time"
            continue
        while words and (re.match(r"^\w+=", words[0]) or words[0] in PREFIXES or words[0].startswith("-")
                         or re.match(r"^[0-9.]+[smh]?$", words[0]) or words[0] in ("timeout", "--kill-after")):
            if words[0] == "timeout" and len(words) > 1:
                words = words[1:]
            words = words[1:]
        if words:
            yield words[0].strip("\"'")


def uses():
    for path in tracked_files():
        full = os.path.join(ROOT, path)
        name = os.path.basename(path)
        is_shell = path.endswith(".sh") or path.startswith(".ci/") or name == "sweep"
        is_make = name == "Makefile" or path.endswith(".mk")
        is_py = path.endswith(".py")
        if not (is_shell or is_make or is_py):
            continue
        try:
            with open(full, encoding="utf-8") as f:
                lines = f.readlines()
        except (UnicodeDecodeError, OSError):
            continue
        if name == "sweep" and lines and "python" in lines[0]:
            is_shell, is_py = False, True
        for no, line in enumerate(lines, 1):
            if is_py:
                for m in PY_CALL.finditer(line):
                    yield path, no, m.group(1)
            elif is_make:
                if line.startswith("\t"):
                    for w in shell_commands(line.replace("$$", "$").lstrip("\t@-")):
                        yield path, no, w
            else:
                for w in shell_commands(line):
                    yield path, no, w


def closure(packages):
    """The packages apt installs for these without recommends (depends, pre-depends)."""
    out = subprocess.run(["apt-cache", "depends", "--recurse", "--no-recommends", "--no-suggests", "--no-conflicts",
                          "--no-breaks", "--no-replaces", "--no-enhances", *packages],
                         capture_output=True, text=True, check=True).stdout
    have = {l.strip() for l in out.splitlines() if l and not l.startswith(" ")}
    # a virtual package or an alternative is listed as "<name>": its providers follow it
    return {p.strip("<>") for p in have}


def main():
    with open(os.path.join(ROOT, "tools/apt-packages.txt")) as f:
        wanted = [re.sub(r"#.*", "", l).strip() for l in f]
    wanted = [w for w in wanted if w]
    installed = closure(wanted)
    by_path = {}
    for path, no, cmd in uses():
        if cmd in SHELL_WORDS or "/" in cmd and not cmd.startswith("/usr/") and not cmd.startswith("/bin"):
            continue
        exe = shutil.which(cmd, path=SYSTEM_PATH)
        if not exe or exe.startswith(ROOT):
            continue
        by_path.setdefault(os.path.realpath(exe), []).append((path, no, cmd))
    if not by_path:
        print("check_packages: no external commands found (is this a checkout?)", file=sys.stderr)
        return 1
    owners = {}
    for exe in by_path:
        # dpkg names the file as installed, which may be /bin/x or /usr/bin/x (merged /usr)
        for cand in (exe, exe.replace("/usr/bin/", "/bin/").replace("/usr/sbin/", "/sbin/")):
            r = subprocess.run(["dpkg-query", "-S", cand], capture_output=True, text=True)
            if r.returncode == 0:
                owners[exe] = r.stdout.split(":")[0].split(",")[0].strip()
                break
    bad = 0
    for exe, where in sorted(by_path.items()):
        pkg = owners.get(exe)
        if pkg is None:
            if exe.startswith(os.path.join(ROOT, ".venv")):
                continue
            print(f"{where[0][0]}:{where[0][1]}: {where[0][2]} ({exe}) belongs to no Debian package: "
                  "install it through tools/bootstrap.sh")
            bad = 1
            continue
        pkg = pkg.split(":")[0]
        # essential and required packages are on every Debian system (debootstrap's minimum)
        fields = subprocess.run(["dpkg-query", "-W", "-f=${Essential} ${Priority}", pkg], capture_output=True,
                                text=True).stdout.split()
        if pkg in installed or "yes" in fields or "required" in fields:
            continue
        print(f"{where[0][0]}:{where[0][1]}: {where[0][2]} comes from package {pkg}, which tools/bootstrap.sh "
              f"does not install: add it to tools/apt-packages.txt ({len(where)} use(s))")
        bad = 1
    n = sum(len(w) for w in by_path.values())
    if not bad:
        print(f"check_packages: {len(by_path)} external commands ({n} uses) all installed by tools/bootstrap.sh")
    return bad


if __name__ == "__main__":
    sys.exit(main())

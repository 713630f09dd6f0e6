"""A point's scenario: the base INI file with some keys set, edited as text.

The base file's own lines, comments and order stay as they are, so the point's
file reads like the base and cablesim's "FILE:LINE:" messages point into it.
The dialect is libinih's as cablesim reads it (sim/scenarios/README.md): `;`
comments after a value (preceded by a space) or `;`/`#` at the start of a
line, indented lines continue the previous key. A key given in the base is
replaced where it stands (all its lines, for a repeated key such as
`[current] point`); a key the base lacks is added at the end of its section,
a section the base lacks at the end of the file.
"""

import re

SECTION_RE = re.compile(r"^\[([^\]]*)\]")
KEY_RE = re.compile(r"^([^=:\s;#][^=:]*?)\s*[=:]")


def _parse(lines):
    """Yield (index, section, key or None) of each line; key is None for
    headers, comments, blanks and continuation lines."""
    section = ""
    for i, raw in enumerate(lines):
        if raw[:1] in (" ", "\t"):
            stripped = raw.strip()
            if stripped and stripped[0] not in ";#":
                yield i, section, None, True  # a continuation of the previous key
                continue
        s = raw.strip()
        m = SECTION_RE.match(s)
        if m:
            section = m.group(1).strip()
            yield i, section, None, False
            continue
        if not s or s[0] in ";#":
            yield i, section, None, False
            continue
        m = KEY_RE.match(s)
        yield i, section, (m.group(1).strip() if m else None), False


def format_value(value):
    """The INI text of a spec value (a number or a string)."""
    if isinstance(value, bool):
        raise ValueError("true/false is not a scenario value")
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, str):
        if "\n" in value or "\r" in value:
            raise ValueError("a value must be one line")
        if value != value.strip() or not value:
            raise ValueError("a value must not be empty or start or end with spaces")
        if " ;" in value or "\t;" in value:
            raise ValueError("a value must not contain ' ;' (it would start a comment)")
        return value
    raise ValueError(f"{type(value).__name__} is not a scenario value (number or string)")


def apply_overrides(base_text, overrides, header=None):
    """Returns (text, where): the base with each (section, key, [values]) set.

    A key with several values becomes several lines (a repeated key).
    where[(section, key)] is the list of 1-based line numbers of the key's
    lines in the result, so cablesim's messages can be traced back."""
    lines = base_text.splitlines()
    owned = {}  # (section, key) -> indices of its lines, continuations included
    last_in_section = {}  # section -> index of its last header or key line
    prev_key = None
    for i, section, key, cont in _parse(lines):
        if cont:
            if prev_key is not None:
                owned[prev_key].append(i)
                last_in_section[section] = i
            continue
        if key is not None:
            prev_key = (section, key)
            owned.setdefault(prev_key, []).append(i)
            last_in_section[section] = i
        elif SECTION_RE.match(lines[i].strip()):
            last_in_section.setdefault(section, i)
            prev_key = None
    replace_at = {}  # line index -> [(tag, new line)], at the key's first line
    drop = set()
    append_after = {}  # line index -> [(tag, new line)]
    new_sections = {}  # section -> [(tag, new line)]
    for section, key, values in overrides:
        tag = (section, key)
        new = [(tag, f"{key} = {format_value(v)}") for v in values]
        mine = owned.get(tag)
        if mine:
            replace_at[mine[0]] = new
            drop.update(mine[1:])
        elif section in last_in_section:
            append_after.setdefault(last_in_section[section], []).extend(new)
        else:
            new_sections.setdefault(section, []).extend(new)
    out = []
    where = {}

    def emit(tag, line):
        out.append(line)
        where.setdefault(tag, []).append(len(out))

    if header:
        out.append(f"; {header}")
    for i, line in enumerate(lines):
        if i in drop:
            continue
        if i in replace_at:
            for tag, new in replace_at[i]:
                emit(tag, new)
        else:
            out.append(line)
        for tag, new in append_after.get(i, []):
            emit(tag, new)
    for section, new in new_sections.items():
        out += ["", f"[{section}]"]
        for tag, line in new:
            emit(tag, line)
    return "\n".join(out) + "\n", where

#!/usr/bin/python3
"""Every external program the project starts must come from a Debian package named in
deploy/debian-packages.txt, so that a fresh Debian 12 machine (with only that list
installed) runs the build, the tests, the benchmarks, the demo and the scripts.

How the programs are collected (from the tracked files, so a new call is seen at once):
- shell (*.sh, the `cohelm` entry script, .ci/run): every word in command position (line
  start, after ; && || | & ( $( ` then do else elif if while until ! { time), after the
  wrappers exec, env, sudo, nohup, timeout; not shell builtins or keywords, not the
  script's own functions, not a variable or a relative path (those are the project's own
  programs). `command -v X`, `type X` and `hash X` are probes: X is optional there.
- Python: the first element of subprocess.run/call/Popen/check_call/check_output([...])
  when it is a literal or a module-level NAME = "literal"; shutil.which("X").
- C++ (tests, tools): which("X"), exec*p("X", ...), and Process/run(label, {"X", ...}).
- JavaScript (test peers): spawn/execFile/execFileSync("X").
- CMake: find_program(VAR NAMES a b) / find_program(VAR a) (any one suffices),
  add_test/execute_process/add_custom_command/add_custom_target COMMAND words.

Each program is looked up on Debian's own PATH (/usr/sbin:/usr/bin:/sbin:/bin: the
interpreter first on PATH here is not Debian's), owned with `dpkg -S` (through symlinks
and alternatives), and accepted when its package is named in the list, is a direct
Depends/Pre-Depends of a listed package (installed whenever the listed one is), or is
Essential/required in Debian (on every Debian system). Anything else fails, naming the
program, the file that starts it and the package to add.

Run directly: external_programs.py [--packages FILE] [--root DIR] [--list]
"""
from __future__ import annotations

import argparse
import functools
import os
import re
import shlex
import subprocess
import sys
from dataclasses import dataclass, field

DEBIAN_PATH = ["/usr/sbin", "/usr/bin", "/sbin", "/bin"]

SHELL_BUILTINS = set("""
: . [ [[ ]] ]] alias bg bind break builtin caller cd command compgen complete compopt continue
declare dirs disown echo enable eval exec exit export false fc fg getopts hash help history jobs
kill let local logout mapfile popd printf pushd pwd read readarray readonly return set shift
shopt source suspend test times trap true type typeset ulimit umask unalias unset wait
if then else elif fi case esac for select while until do done in function time coproc { } !
""".split())
WRAPPERS = {"exec", "env", "sudo", "nohup", "time", "timeout", "nice", "setsid", "stdbuf", "xvfb-run"}
PROBES = {"command", "type", "hash"}
# Words after which a shell word is in command position again.
SEPARATORS = {";", "&&", "||", "|", "&", "(", "((", "then", "do", "else", "elif", "if", "while",
              "until", "!", "{", ";;", "|&"}
# The checker and its test hold examples of calls in their text; they start only dpkg and git.
SELF = {"tests/unit/deploy/external_programs.py", "tests/unit/deploy/test_programs.py"}
PROGRAM_NAME = re.compile(r"^(/[A-Za-z0-9_./+-]+|[A-Za-z_][A-Za-z0-9_.+-]*)$")


@dataclass
class Use:
    program: str          # a name looked up on PATH, or an absolute path
    where: str            # file:line
    optional: bool = False  # only probed (command -v), or a find_program alternative
    alternatives: tuple[str, ...] = ()  # find_program NAMES: any one of these suffices


@dataclass
class Scan:
    uses: list[Use] = field(default_factory=list)

    def add(self, program: str, where: str, optional: bool = False, alternatives: tuple[str, ...] = ()):
        if PROGRAM_NAME.match(program):
            self.uses.append(Use(program, where, optional, alternatives or (program,)))


# ---------------------------------------------------------------- shell

def _command_substitutions(line: str) -> tuple[str, list[str]]:
    """Cuts every $( ... ) and ` ... ` out of a line (balanced), returning the line with a
    placeholder word and the inner command lines (which are scanned as commands too)."""
    inner: list[str] = []
    out = []
    i = 0
    while i < len(line):
        if line.startswith("$((", i):  # arithmetic, not a command
            depth, j = 0, i + 1
            while j < len(line):
                depth += {"(": 1, ")": -1}.get(line[j], 0)
                j += 1
                if depth == 0:
                    break
            out.append("0")
            i = j
        elif line.startswith("$(", i):
            depth, j = 1, i + 2
            while j < len(line) and depth:
                depth += {"(": 1, ")": -1}.get(line[j], 0)
                j += 1
            body = line[i + 2:j - 1]
            sub_line, sub_inner = _command_substitutions(body)
            inner.append(sub_line)
            inner.extend(sub_inner)
            out.append("SUBST")
            i = j
        elif line[i] == "`":
            j = line.find("`", i + 1)
            j = len(line) if j < 0 else j
            inner.append(line[i + 1:j])
            out.append("SUBST")
            i = j + 1
        else:
            out.append(line[i])
            i += 1
    return "".join(out), inner


def _strip_heredocs(text: str) -> list[str]:
    """The lines of a script with the bodies of here-documents blanked (kept as empty lines,
    so that line numbers stay right)."""
    lines = text.splitlines()
    out, i = [], 0
    while i < len(lines):
        out.append(lines[i])
        m = re.search(r"<<-?\s*(['\"]?)([A-Za-z_][A-Za-z0-9_]*)\1", lines[i])
        i += 1
        if m and not lines[i - 1].lstrip().startswith("#"):
            while i < len(lines) and lines[i].strip() != m.group(2):
                out.append("")
                i += 1
            if i < len(lines):  # the delimiter line
                out.append("")
                i += 1
    return out


def _strip_quotes_and_comments(text: str) -> str:
    """Blanks comments and the insides of single-quoted strings (an awk or sed program is
    not a command line), keeping newlines. Double-quoted text stays: its $( ) are commands."""
    out, i, n = [], 0, len(text)
    state = "code"
    while i < n:
        c = text[i]
        if c == "\\" and i + 1 < n and state in ("code", "double"):  # an escaped character
            out.append(text[i:i + 2])
            i += 2
            continue
        if state == "code":
            if c == "'":
                state = "single"
                out.append("''")
            elif c == '"':
                state = "double"
                out.append(c)
            elif c == "#" and (i == 0 or text[i - 1] in " \t\n;(|&"):
                state = "comment"
            else:
                out.append(c)
        elif state == "single":
            if c == "'":
                state = "code"
            elif c == "\n":
                out.append(c)
        elif state == "double":
            if c == '"':
                state = "code"
            out.append(c)
        elif state == "comment":
            if c == "\n":
                state = "code"
                out.append(c)
        i += 1
    return "".join(out)


def _logical_lines(text: str):
    """(line number, logical line): here-documents, comments and single-quoted text blanked,
    continuations joined."""
    lines = _strip_quotes_and_comments("\n".join(_strip_heredocs(text))).split("\n")
    i = 0
    while i < len(lines):
        start = i
        cur = lines[i]
        while cur.endswith("\\") and i + 1 < len(lines):
            i += 1
            cur = cur[:-1] + " " + lines[i]
        i += 1
        yield start + 1, cur


def _shell_words(line: str) -> list[str]:
    lexer = shlex.shlex(line, posix=True, punctuation_chars=";&|()<>")
    lexer.whitespace_split = True
    lexer.commenters = "#"
    try:
        return list(lexer)
    except ValueError:  # an unbalanced quote spanning lines: scan what is there
        return line.split()


def _shell_functions(text: str) -> set[str]:
    functions = set(re.findall(r"(?m)^\s*(?:function\s+)?([A-Za-z_][A-Za-z0-9_]*)\s*\(\)", text))
    return functions | set(re.findall(r"(?m)^\s*function\s+([A-Za-z_][A-Za-z0-9_]*)", text))


# source "$ROOT/tools/x.sh" (or . "${DIR}/x.sh"): the functions of x.sh are the script's own too.
SOURCED = re.compile(r"(?:^|[\s;|&])(?:source|\.)\s+\"?\$\{?[A-Za-z_][A-Za-z0-9_]*\}?/([A-Za-z0-9_./-]+)\"?")


def scan_shell(text: str, where: str, scan: Scan, root: str | None = None) -> None:
    functions = _shell_functions(text)
    for rel in SOURCED.findall(text) if root else []:
        for cand in (rel, os.path.join(os.path.dirname(where.split(":")[0]), rel)):
            path = os.path.normpath(os.path.join(root, cand))
            if os.path.isfile(path):
                with open(path, errors="replace") as fh:
                    functions |= _shell_functions(fh.read())
                break
    # NAME=/usr/bin/prog (or NAME="${NAME:-/usr/bin/prog}"): "$NAME" in command position is prog
    paths = {m.group(1): m.group(2) for m in re.finditer(
        r"(?m)^\s*(?:export\s+|local\s+|readonly\s+)?([A-Za-z_][A-Za-z0-9_]*)=[\"']?(?:\$\{\1:-)?(/[A-Za-z0-9_./+-]+)", text)}
    for lineno, raw in _logical_lines(text):
        line, inner = _command_substitutions(raw)
        for cmdline in [line, *inner]:
            _scan_shell_line(cmdline, f"{where}:{lineno}", functions, scan, paths)


def _scan_shell_line(line: str, where: str, functions: set[str], scan: Scan,
                     paths: dict[str, str] | None = None) -> None:
    words = _shell_words(line)
    pending: list[tuple[str, bool]] = []  # this segment's programs: a case pattern's ")" drops them
    expect_cmd = True
    skip_until_sep = False   # after for/case/select: a word list, not a command
    wrapper_args = False     # after env/sudo/timeout: options and VAR=value come first
    probe = False
    skip_next = False        # the target of a redirection
    closer = None            # inside an array assignment "( ... )" or arithmetic "(( ... ))"
    depth = 0

    def commit():
        for prog, optional in pending:
            scan.add(prog, where, optional=optional)
        pending.clear()

    for k, w in enumerate(words):
        if closer:
            if w == closer or (closer == "))" and w == ")" and k > 0 and words[k - 1] == ")"):
                closer = None
            continue
        if skip_next:
            skip_next = False
            continue
        if w in (">", ">>", "<", ">&", "<&", "&>", "2>", "<<", "<<<") or re.match(r"^[0-9]*[<>]+&?$", w):
            skip_next = not w.endswith("&")
            continue
        if w == "((" or (w == "(" and k + 1 < len(words) and words[k + 1] == "("):
            closer = "))"
            continue
        if re.match(r"^[A-Za-z_][A-Za-z0-9_]*\+?=$", w) and k + 1 < len(words) and words[k + 1] == "(":
            closer = ")"  # VAR=( word ... ): an array, not a command
            continue
        if w == "(":
            depth += 1
        if w == ")":
            if depth == 0:  # a case pattern ends: what came before was no command
                pending.clear()
                expect_cmd, skip_until_sep, wrapper_args, probe = True, False, False, False
                continue
            depth -= 1
        if w in SEPARATORS:
            commit()
            expect_cmd, skip_until_sep, wrapper_args, probe = True, False, False, False
            continue
        if skip_until_sep:
            continue
        if probe:
            if not w.startswith("-"):
                pending.append((w, True))
            continue
        if not expect_cmd:
            continue
        if re.match(r"^[A-Za-z_][A-Za-z0-9_]*(\[[^]]*\])?\+?=", w):  # VAR=value prefix
            continue
        if wrapper_args and (w.startswith("-") or re.match(r"^[0-9.]+[smhd]?$", w)):
            continue
        if w in ("for", "case", "select"):
            skip_until_sep = True
            continue
        if w in PROBES:
            probe = True
            continue
        if w in WRAPPERS:
            if w not in ("exec", "time"):
                pending.append((w, False))
            wrapper_args = True
            continue
        expect_cmd = False
        wrapper_args = False
        if w in SHELL_BUILTINS or w in functions:
            continue
        var = re.match(r"^\$\{?([A-Za-z_][A-Za-z0-9_]*)\}?$", w)
        if var and paths and var.group(1) in paths and not paths[var.group(1)].startswith(("/opt/", "/work/")):
            pending.append((paths[var.group(1)], False))
            continue
        if w.startswith(("$", "./", "../", "~")) or "$" in w or w == "SUBST":
            continue  # the project's own programs, or a program chosen at run time
        pending.append((w, False))
    commit()


# ---------------------------------------------------------------- Python, C++, JS, CMake

def scan_python(text: str, where: str, scan: Scan) -> None:
    consts = dict(re.findall(r"(?m)^([A-Z_][A-Z0-9_]*)\s*=\s*[\"']([^\"']+)[\"']", text))
    call = re.compile(r"subprocess\.(?:run|call|Popen|check_call|check_output)\(\s*\[\s*"
                      r"(?:[\"']([^\"']+)[\"']|([A-Z_][A-Z0-9_]*)\b)")
    for m in call.finditer(text):
        line = text.count("\n", 0, m.start()) + 1
        prog = m.group(1) or consts.get(m.group(2) or "")
        if prog:
            scan.add(prog, f"{where}:{line}")
    for m in re.finditer(r"shutil\.which\(\s*[\"']([^\"']+)[\"']", text):
        scan.add(m.group(1), f"{where}:{text.count(chr(10), 0, m.start()) + 1}")


def scan_cpp(text: str, where: str, scan: Scan) -> None:
    patterns = [r"\bwhich\(\s*\"([^\"]+)\"", r"\bexec[lv]p?e?\(\s*\"([^\"]+)\"",
                r"\b(?:Process|run)\s*[({]\s*\"[^\"]*\"\s*,\s*(?:std::vector<std::string>)?\s*\{\s*\"([^\"]+)\""]
    for p in patterns:
        for m in re.finditer(p, text):
            scan.add(m.group(1), f"{where}:{text.count(chr(10), 0, m.start()) + 1}")


def scan_js(text: str, where: str, scan: Scan) -> None:
    for m in re.finditer(r"\b(?:spawn|spawnSync|execFile|execFileSync)\(\s*[\"'`]([^\"'`]+)[\"'`]", text):
        scan.add(m.group(1), f"{where}:{text.count(chr(10), 0, m.start()) + 1}")


def scan_cmake(text: str, where: str, scan: Scan) -> None:
    for m in re.finditer(r"find_program\(\s*(\w+)\s+([^)]*)\)", text, re.S):
        words = [w for w in m.group(2).split() if not w.isupper() or w == "NAMES"]
        names = tuple(w for w in words if w != "NAMES" and not w.startswith("$"))
        line = f"{where}:{text.count(chr(10), 0, m.start()) + 1}"
        if names:
            scan.add(names[0], line, alternatives=names)
    for m in re.finditer(r"\bCOMMAND\s+((?:\S+\s+){0,6})", text):
        line = f"{where}:{text.count(chr(10), 0, m.start()) + 1}"
        for w in m.group(1).split():
            if w in ("${CMAKE_COMMAND}", "-E", "env") or "=" in w:
                continue
            if not w.startswith("$") and "::" not in w and not w.startswith("-"):
                scan.add(w, line)
            break


def tracked_files(root: str) -> list[str]:
    out = subprocess.run(["git", "-C", root, "ls-files", "-co", "--exclude-standard"],
                         check=True, capture_output=True, text=True).stdout
    return [f for f in out.splitlines() if os.path.isfile(os.path.join(root, f))]


def _add_test_command_targets(root: str, files: list[str]) -> set[str]:
    """Names of CMake targets (executables): `COMMAND name` of those is the project's own."""
    names = set()
    for f in files:
        if f.endswith(("CMakeLists.txt", ".cmake")):
            with open(os.path.join(root, f), errors="replace") as fh:
                text = fh.read()
            names |= set(re.findall(r"\b(?:add_executable|cohelm_\w+)\(\s*([A-Za-z_][\w-]*)", text))
    return names


def scan_tree(root: str) -> Scan:
    scan = Scan()
    files = tracked_files(root)
    for f in files:
        if "node_modules/" in f or f.startswith(("build", "runs/")) or f in SELF:
            continue
        path = os.path.join(root, f)
        try:
            with open(path, errors="replace") as fh:
                text = fh.read()
        except OSError:
            continue
        first = text.split("\n", 1)[0]
        if f.endswith(".sh") or f in ("cohelm", ".ci/run") or re.match(r"#!.*\b(ba|da)?sh\b", first):
            scan_shell(text, f, scan, root)
        elif f.endswith(".py") or re.match(r"#!.*python", first):
            scan_python(text, f, scan)
        elif f.endswith((".cpp", ".hpp", ".cc", ".h")):
            scan_cpp(text, f, scan)
        elif f.endswith((".js", ".mjs", ".cjs", ".ts")):
            scan_js(text, f, scan)
        elif f.endswith(("CMakeLists.txt", ".cmake")):
            scan_cmake(text, f, scan)
    targets = _add_test_command_targets(root, files)
    scan.uses = [u for u in scan.uses if u.program not in targets]
    return scan


# ---------------------------------------------------------------- packages

def read_list(path: str) -> list[str]:
    with open(path) as f:
        return [w for w in (line.split("#", 1)[0].strip() for line in f) if w]


@functools.lru_cache(maxsize=None)
def _dpkg_query_cached(fmt: str, pkgs: tuple[str, ...]) -> tuple[str, ...]:
    p = subprocess.run(["dpkg-query", "-W", "-f", fmt, *pkgs], capture_output=True, text=True)
    return tuple(p.stdout.splitlines())


def _dpkg_query(fmt: str, *pkgs: str) -> list[str]:
    return list(_dpkg_query_cached(fmt, tuple(pkgs)))


def base_system() -> set[str]:
    """Packages every Debian system has: Essential, or of priority required."""
    out = set()
    for row in _dpkg_query("${Package} ${Essential} ${Priority}\n"):
        parts = row.split()
        if len(parts) >= 2 and ("yes" in parts[1:] or "required" in parts[1:]):
            out.add(parts[0])
    return out


def allowed_packages(listed: list[str]) -> dict[str, str]:
    """package -> why it is certain to be installed."""
    allowed = {p: "named in the list" for p in listed}
    for row in _dpkg_query("${Package}\t${Depends}, ${Pre-Depends}\n", *listed):
        pkg, _, deps = row.partition("\t")
        for dep in re.split(r"[,|]", deps):
            name = dep.strip().split(" ")[0].split(":")[0]
            if name and name not in allowed:
                allowed[name] = f"a dependency of {pkg}"
    for p in base_system():
        allowed.setdefault(p, "in every Debian system")
    return allowed


def locate(program: str) -> str | None:
    if program.startswith("/"):
        return program if os.path.exists(program) else None
    for d in DEBIAN_PATH:
        p = os.path.join(d, program)
        if os.path.isfile(p) and os.access(p, os.X_OK):
            return p
    return None


def _candidates(path: str) -> list[str]:
    out = []
    for c in (path, os.path.realpath(path)):
        out.append(c)
        # merged /usr: dpkg may know the file under /bin while PATH finds it in /usr/bin
        for a, b in (("/usr/bin/", "/bin/"), ("/usr/sbin/", "/sbin/"), ("/bin/", "/usr/bin/"), ("/sbin/", "/usr/sbin/")):
            if c.startswith(a):
                out.append(b + c[len(a):])
    return out


_OWNERS: dict[str, str] = {}


def _load_owners(paths: list[str]) -> None:
    """One `dpkg -S` for many files (it is slow per call)."""
    todo = sorted({c for p in paths for c in _candidates(p)} - set(_OWNERS))
    if not todo:
        return
    out = subprocess.run(["dpkg", "-S", *todo], capture_output=True, text=True).stdout
    for row in out.splitlines():
        if row.startswith("diversion by"):
            continue
        pkgs, _, file = row.partition(": ")
        first = pkgs.split(",")[0].strip().split(":")[0]
        if first and file:
            _OWNERS.setdefault(file.strip(), first)
    for c in todo:
        _OWNERS.setdefault(c, "")


def owner(path: str) -> str | None:
    """The package owning a file, through symlinks and alternatives."""
    _load_owners([path])
    for c in _candidates(path):
        if _OWNERS.get(c):
            return _OWNERS[c]
    return None


@dataclass
class Finding:
    program: str
    where: list[str]
    path: str | None
    package: str | None
    why: str | None  # None: not accepted

    @property
    def ok(self) -> bool:
        return self.why is not None


def check(root: str, package_list: str) -> tuple[list[Finding], list[str]]:
    """Returns (findings, problems): one problem line per program a fresh machine lacks."""
    scan = scan_tree(root)
    allowed = allowed_packages(read_list(package_list))
    by_program: dict[tuple[str, ...], list[Use]] = {}
    for u in scan.uses:
        by_program.setdefault(u.alternatives, []).append(u)
    _load_owners([p for alts in by_program for p in map(locate, alts) if p])
    findings, problems = [], []
    for alts, uses in sorted(by_program.items()):
        optional = all(u.optional for u in uses)
        where = sorted({u.where for u in uses})
        best: Finding | None = None
        for prog in alts:
            path = locate(prog)
            pkg = owner(path) if path else None
            f = Finding(prog, where, path, pkg, allowed.get(pkg) if pkg else None)
            if f.ok:
                best = f
                break
            best = best or f
        assert best is not None
        findings.append(best)
        if best.ok or optional:
            continue
        names = " or ".join(alts)
        if best.path is None:
            problems.append(f"{names}: started by {where[0]} but not installed by any Debian package here; "
                            f"install the package that provides it and name it in {os.path.basename(package_list)}")
        elif best.package is None:
            problems.append(f"{names}: {best.path} (started by {where[0]}) belongs to no Debian package")
        else:
            problems.append(f"{names}: {best.path} (started by {where[0]}) comes from Debian package "
                            f"'{best.package}', which {os.path.basename(package_list)} does not name: add it")
    return findings, problems


def main() -> int:
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--root", default=os.path.abspath(os.path.join(here, "../../..")))
    ap.add_argument("--packages", help="package list (default: ROOT/deploy/debian-packages.txt)")
    ap.add_argument("--list", action="store_true", help="print every program and its package")
    a = ap.parse_args()
    pkgs = a.packages or os.path.join(a.root, "deploy/debian-packages.txt")
    findings, problems = check(a.root, pkgs)
    if a.list:
        for f in findings:
            print(f"{f.program:24} {f.package or '-':28} {f.why or 'NOT ACCEPTED':32} {f.where[0]}")
    for p in problems:
        print("missing:", p, file=sys.stderr)
    print(f"{len(findings)} external programs, {len(problems)} not provided by the package list")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())

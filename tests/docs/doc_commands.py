#!/usr/bin/env python3
"""Runs the drumix commands that README.md and docs/*.md show, on the demo study, and fails on an
error or on a query that returns no rows.

Usage: doc_commands.py SOURCE_DIR DRUMIX [--list]

A command is a line of a fenced sh block (README) or of an indented block (docs) that starts with
`drumix` or `build/drumix`; the lines after it that start with neither continue it (a quoted SQL
statement over several lines). Commands with placeholders (STUDY.json, FILE, DIR, <id>, [...]),
under mpirun or sbatch, or that would run a study other than the demo are listed as skipped; the
others run in a scratch copy of the project's jobs/, examples/ and committed results databases,
in the order the pages give them, after the demo study has run. `validate` and `plan` run on any study file (they run nothing).
"""
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile

PLACEHOLDER = re.compile(r"\b(STUDY|FILE|DIR|JOB|SQL|NAME|PATH|N|K|T|S|CASE|METRES|SECONDS)\b"
                         r"(\.json)?|<[^>]+>|\[|\.\.\.|\bID\b")
CHEAP = ("validate", "plan")
SUBCOMMANDS = ("validate", "plan", "run", "status", "report", "query", "simulate", "index",
               "calibrate", "worker")


def blocks(path):
    """The code lines of a page: fenced blocks and indented blocks."""
    lines = open(path, encoding="utf-8").read().split("\n")
    fenced = False
    for number, line in enumerate(lines, 1):
        if line.strip().startswith("```"):
            fenced = not fenced
            continue
        if fenced or line.startswith("    "):
            yield number, line.strip()


def open_quote(command):
    """True while a command's quoted text (an SQL statement over several lines) is not closed."""
    try:
        shlex.split(command)
        return False
    except ValueError:
        return True


def commands(path):
    current = None
    for number, line in blocks(path):
        text = line.split("  #")[0].rstrip() if not line.startswith("#") else ""
        words = text.split()
        if re.match(r"^(build/)?drumix\s", text) and len(words) > 1 and words[1] in SUBCOMMANDS:
            if current:
                yield current
            current = [number, text]
        elif current and text and (open_quote(current[1])
                                   or not re.match(r"^[a-z][\w./-]*(\s|$)", text)):
            current[1] += " " + text
        else:
            if current:
                yield current
            current = None
    if current:
        yield current


def skip_reason(command):
    words = command.split()
    sub = words[1] if len(words) > 1 else ""
    if PLACEHOLDER.search(command.split('"')[0]):
        return "placeholders"
    if sub in CHEAP:
        return None
    if "mpirun" in command or "sbatch" in command:
        return "cluster"
    for word in words:
        if word.startswith("jobs/") and word.endswith(".json") and word != "jobs/demo.json":
            return "not the demo"
        if word.startswith("results/") and not word.startswith("results/demo"):
            study = word.split("/")[1] if "/" in word else ""
            if not os.path.isfile(os.path.join(SOURCE, "results", study, "study.sqlite")):
                return "no committed database"
    if sub in ("run", "simulate", "calibrate") and "jobs/demo" not in command:
        return "a long run"
    if sub == "calibrate":
        return "a long run"
    return None


SOURCE = "."


def main():
    global SOURCE
    source, drumix = sys.argv[1], sys.argv[2]
    SOURCE = source
    listing = "--list" in sys.argv
    pages = [os.path.join(source, "README.md")] + sorted(
        os.path.join(source, "docs", f) for f in os.listdir(os.path.join(source, "docs"))
        if f.endswith(".md"))
    found = []
    for page in pages:
        for number, command in commands(page):
            found.append((os.path.relpath(page, source), number, command))
    work = tempfile.mkdtemp(prefix="drumix-doc-commands-")
    failures = []
    ran = 0
    try:
        for folder in ("jobs", "examples"):
            shutil.copytree(os.path.join(source, folder), os.path.join(work, folder))
        # The committed results databases, for the pages' queries of the reference studies.
        for study in sorted(os.listdir(os.path.join(source, "results"))):
            database = os.path.join(source, "results", study, "study.sqlite")
            if study != "demo" and os.path.isfile(database):
                os.makedirs(os.path.join(work, "results", study))
                shutil.copy(database, os.path.join(work, "results", study, "study.sqlite"))
        os.makedirs(os.path.join(work, "build"))
        os.symlink(os.path.abspath(drumix), os.path.join(work, "build", "drumix"))
        env = dict(os.environ, PATH=os.path.join(work, "build") + os.pathsep + os.environ["PATH"])
        demo = subprocess.run(["build/drumix", "run", "jobs/demo.json"], cwd=work, env=env,
                              capture_output=True, text=True, timeout=1200)
        if demo.returncode != 0:
            print(demo.stderr[-3000:])
            print("FAIL: the demo study did not run")
            return 1
        for page, number, command in found:
            reason = skip_reason(command)
            where = f"{page}:{number}"
            if reason:
                print(f"skip ({reason}) {where}: {command[:100]}")
                continue
            if listing:
                print(f"run {where}: {command[:100]}")
                continue
            args = shlex.split(command)
            if args[0] == "drumix":
                args[0] = "build/drumix"
            result = subprocess.run(args, cwd=work, env=env, capture_output=True, text=True,
                                    timeout=600)
            ran += 1
            problem = None
            if result.returncode != 0:
                problem = f"exit {result.returncode}: {result.stderr.strip()[-500:]}"
            elif args[1] == "query" and len(result.stdout.strip().split("\n")) < 2:
                problem = "the query returned no rows"
            if problem:
                failures.append(f"{where}: {command[:120]}\n    {problem}")
                print(f"FAIL {where}: {command[:100]}\n    {problem}")
            else:
                print(f"ok   {where}: {command[:100]}")
    finally:
        shutil.rmtree(work, ignore_errors=True)
    if listing:
        return 0
    print(f"{ran} commands run, {len(failures)} failed")
    if ran < 10:
        print("FAIL: fewer than 10 commands found to run: the pages' blocks were not read")
        return 1
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

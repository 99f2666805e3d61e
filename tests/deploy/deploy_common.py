"""Shared readers for the deploy tests: the Dockerfile's stages, the README, the manifests."""
import json
import os
import re
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
DEPLOY = os.path.join(ROOT, "deploy")
K8S = os.path.join(DEPLOY, "k8s")


class Checks:
    """Collects failures so one run names all of them."""

    def __init__(self, name):
        self.name = name
        self.failures = []
        self.passed = 0

    def check(self, ok, what):
        if ok:
            self.passed += 1
        else:
            self.failures.append(what)
        return ok

    def done(self):
        for f in self.failures:
            print(f"FAIL: {f}")
        print(f"{self.name}: {self.passed} checks passed, {len(self.failures)} failed")
        sys.exit(1 if self.failures else 0)


def read(path):
    with open(os.path.join(ROOT, path), encoding="utf-8") as f:
        return f.read()


def dockerfile_stages(text=None):
    """{stage name: [(INSTRUCTION, arguments)]}, continuation lines joined, comments dropped."""
    text = read("deploy/Dockerfile") if text is None else text
    text = re.sub(r"\\\n", " ", text)
    stages, current = {}, None
    for line in text.splitlines():
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        instr, _, args = line.partition(" ")
        instr = instr.upper()
        args = re.sub(r"\s+", " ", args.strip())
        if instr == "FROM":
            m = re.match(r"(\S+)(?: AS (\S+))?$", args, re.I)
            current = m.group(2) or m.group(1)
            stages[current] = [("FROM", m.group(1))]
            continue
        stages.setdefault(current, []).append((instr, args))
    return stages


def exec_form(args):
    """The words of an exec-form instruction argument (JSON array)."""
    return json.loads(args)


def env_of(stage):
    env = {}
    for instr, args in stage:
        if instr == "ENV":
            for kv in args.split(" "):
                k, _, v = kv.partition("=")
                env[k] = v
    return env


def load_yaml_docs(path):
    import yaml

    with open(path, encoding="utf-8") as f:
        return [d for d in yaml.safe_load_all(f) if d is not None]


def manifests(folder):
    """Every object of the YAML files of a kustomization folder, with its file."""
    import yaml

    with open(os.path.join(folder, "kustomization.yaml"), encoding="utf-8") as f:
        kust = yaml.safe_load(f)
    objs = []
    for r in kust.get("resources", []):
        p = os.path.join(folder, r)
        if os.path.isfile(p):
            objs += [(r, d) for d in load_yaml_docs(p)]
    return kust, objs

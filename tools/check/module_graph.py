#!/usr/bin/env python3
"""Checks the source tree against the module graph of CONTRIBUTING.md.

The allowed graph is the fenced block that opens with the line ```module-graph in
CONTRIBUTING.md. Each line is `target: dep1 dep2 ...  # comment`; targets are named
without the `sylva_` prefix, and the keyword `vulkan` in a list lets that target include
Vulkan headers and link Vulkan. A dependency is allowed only when it is listed: the lists
name transitive dependencies explicitly, nothing is inferred.

Checks, each failure one line `file:line: target: rule`:
  a) `#include "sylva/<m>/..."` (or <sylva/<m>/...>) in a target's .h/.hpp/.cpp files
     names the target itself or a module on its list;
  b) `#include <vulkan/...>` / <vulkan.h> only in targets whose list has `vulkan`;
  c) every `sylva::<m>` / `sylva_<m>` in a target's `target_link_libraries` calls is on
     its list, and `Vulkan::*` only for `vulkan` targets;
  d) every target's folder exists, and every folder under renderer/ and server/ that has
     a CMakeLists.txt or sources belongs to a target.
  e) no source outside renderer/vk (the other targets' folders, tests/ and tools/) calls a
     Vulkan function (`vkSomething(`): the renderer reaches Vulkan through sylva_vk only;
  f) no source under server/ names a `vk::` type (the service and the CLI get their
     renderer from render::make_forest_renderer or the factory, never a Vulkan context).
Includes are read the way the preprocessor reads them: comments, string literals (raw
ones too) and `#if 0` blocks are not includes; calls and names likewise skip comments and
string literals.

Usage: module_graph.py [--root DIR] | --self-test
Exit 0 when everything is allowed, 1 otherwise (or when the self-test fails).
"""
import argparse
import contextlib
import io
import os
import re
import sys
import tempfile

# Each target's source folder, relative to the repository root.
TARGET_FOLDERS = {
    "model": "renderer/model",
    "texture": "renderer/texture",
    "scene": "renderer/scene",
    "lidar": "renderer/lidar",
    "gltf": "renderer/gltf",
    "frame": "renderer/frame",
    "image": "renderer/image",
    "vk": "renderer/vk",
    "render": "renderer/render",
    "bench": "renderer/bench",
    "batch": "server/batch",
    "api": "server/api",
    "http": "server/http",
    "app": "server/app",
}
# Where a target's target_link_libraries calls are when not in <folder>/CMakeLists.txt.
# (A <folder>/CMakeLists.txt is read as well when there is one.)
TARGET_CMAKE = {
    "batch": "server/CMakeLists.txt",
    "api": "server/CMakeLists.txt",
    "http": "server/CMakeLists.txt",
    "app": "server/CMakeLists.txt",
}
# CMake target names other than sylva_<t> / sylva::<t> that belong to a module.
TARGET_ALIASES = {"sylva": "app"}
# The only target whose sources may call Vulkan functions, and the folders beside the
# targets' whose sources are checked for such calls too (rule e).
VULKAN_OWNER = "vk"
VULKAN_CALL_EXTRA_FOLDERS = ("tests", "tools")
# Rule f), the folders whose sources must not name a `vk::` type.
VK_TYPE_FREE_FOLDERS = ("server",)

GRAPH_FILE = "CONTRIBUTING.md"
GRAPH_FENCE = "```module-graph"
VULKAN = "vulkan"
SOURCE_EXTS = (".h", ".hpp", ".cpp")


class Config:
    def __init__(self, folders=None, cmake=None, aliases=None, graph_file=GRAPH_FILE,
                 call_extra=None, vk_type_free=None):
        self.folders = dict(TARGET_FOLDERS if folders is None else folders)
        self.cmake = dict(TARGET_CMAKE if cmake is None else cmake)
        self.aliases = dict(TARGET_ALIASES if aliases is None else aliases)
        self.graph_file = graph_file
        self.call_extra = tuple(VULKAN_CALL_EXTRA_FOLDERS if call_extra is None else call_extra)
        self.vk_type_free = tuple(VK_TYPE_FREE_FOLDERS if vk_type_free is None else vk_type_free)


class Report:
    def __init__(self):
        self.errors = []
        self.includes_checked = 0
        self.links_checked = 0

    def error(self, where, line, target, message):
        self.errors.append((where, line, target, message))

    def lines(self):
        return [f"{w}:{l}: {t}: {m}" for w, l, t, m in sorted(set(self.errors))]


# --- the graph ---------------------------------------------------------------------------

def parse_graph(text, graph_file, report):
    """Returns {target: (set of deps, vulkan allowed, line)} from the fenced block."""
    lines = text.splitlines()
    starts = [i for i, l in enumerate(lines) if l.strip() == GRAPH_FENCE]
    if not starts:
        report.error(graph_file, 1, "-", f"no fenced block opening with {GRAPH_FENCE}")
        return None
    if len(starts) > 1:
        report.error(graph_file, starts[1] + 1, "-", f"a second {GRAPH_FENCE} block")
    start = starts[0]
    end = next((i for i in range(start + 1, len(lines)) if lines[i].strip() == "```"), None)
    if end is None:
        report.error(graph_file, start + 1, "-", f"the {GRAPH_FENCE} block is not closed by ```")
        return None
    graph = {}
    for i in range(start + 1, end):
        number = i + 1
        body = lines[i].split("#", 1)[0].strip()
        if not body:
            continue
        target, colon, deps = body.partition(":")
        target = target.strip()
        if not colon or not re.fullmatch(r"[a-z][a-z0-9_]*", target):
            report.error(graph_file, number, target or "-", "not a `target: deps ...` line")
            continue
        if target in graph:
            report.error(graph_file, number, target, "target listed twice in the module graph")
            continue
        words = deps.split()
        vulkan = VULKAN in words
        graph[target] = ({w for w in words if w != VULKAN}, vulkan, number)
        if len(set(words)) != len(words):
            report.error(graph_file, number, target, "a dependency is listed twice")
    return graph


def check_graph(graph, config, report):
    gf = config.graph_file
    for target, (deps, _, line) in graph.items():
        if target not in config.folders:
            report.error(gf, line, target, "target has no folder in TARGET_FOLDERS "
                         "(tools/check/module_graph.py)")
        if target in deps:
            report.error(gf, line, target, "target lists itself as a dependency")
        for dep in sorted(deps - set(graph)):
            report.error(gf, line, target, f"dependency {dep} is not a target of the graph")
    for target in sorted(set(config.folders) - set(graph)):
        report.error(gf, 1, target, f"target of TARGET_FOLDERS missing from the "
                     f"{GRAPH_FENCE} block")
    # The graph must be acyclic.
    state = {}

    def visit(t, path):
        state[t] = 1
        for d in sorted(graph[t][0]):
            if d not in graph:
                continue
            if state.get(d) == 1:
                cycle = path[path.index(d):] + [d]
                report.error(gf, graph[t][2], t, "dependency cycle: " + " -> ".join(cycle))
            elif d not in state:
                visit(d, path + [d])
        state[t] = 2

    for t in sorted(graph):
        if t not in state:
            visit(t, [t])


# --- C++ sources -------------------------------------------------------------------------

def directives(text):
    """Yields (line, directive text) for each preprocessor directive, outside comments and
    string literals, with the directive's own comments removed."""
    i, n, line = 0, len(text), 1
    at_line_start = True
    while i < n:
        c = text[i]
        if c == "\n":
            line += 1
            at_line_start = True
            i += 1
            continue
        if c in " \t\r\f\v":
            i += 1
            continue
        if text.startswith("//", i):
            j = text.find("\n", i)
            i = n if j < 0 else j
            continue
        if text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            line += text.count("\n", i, j)
            i = j
            continue
        if c == "#" and at_line_start:
            start_line, parts = line, []
            i += 1
            while i < n and text[i] != "\n":
                if text.startswith("\\\n", i):
                    line += 1
                    i += 2
                    continue
                if text.startswith("//", i):
                    while i < n and text[i] != "\n":
                        i += 1
                    break
                if text.startswith("/*", i):
                    j = text.find("*/", i + 2)
                    j = n if j < 0 else j + 2
                    line += text.count("\n", i, j)
                    parts.append(" ")
                    i = j
                    continue
                if text[i] in "\"'":
                    j = skip_quoted(text, i)
                    parts.append(text[i:j])
                    i = j
                    continue
                parts.append(text[i])
                i += 1
            yield start_line, "".join(parts).strip()
            continue
        at_line_start = False
        if c == '"' or c == "'":
            if c == "'" and is_digit_separator(text, i):
                i += 1
                continue
            if c == '"' and raw_prefix(text, i):
                j = skip_raw(text, i)
            else:
                j = skip_quoted(text, i)
            line += text.count("\n", i, j)
            i = j
            continue
        i += 1


def skip_quoted(text, i):
    quote, j, n = text[i], i + 1, len(text)
    while j < n:
        if text[j] == "\\":
            j += 2
            continue
        if text[j] == quote or text[j] == "\n":
            return j + 1 if text[j] == quote else j
        j += 1
    return n


def raw_prefix(text, i):
    """Whether the " at i opens a raw string literal (R, LR, uR, UR, u8R)."""
    k = i
    while k > 0 and (text[k - 1].isalnum() or text[k - 1] == "_"):
        k -= 1
    return text[k:i] in ("R", "LR", "uR", "UR", "u8R")


def skip_raw(text, i):
    m = re.match(r'"([^()\\\s]{0,16})\(', text[i:])
    if not m:
        return skip_quoted(text, i)
    close = ")" + m.group(1) + '"'
    j = text.find(close, i + m.end())
    return len(text) if j < 0 else j + len(close)


def is_digit_separator(text, i):
    """A ' inside a number (1'000'000) rather than a character literal."""
    j = i
    while j > 0 and (text[j - 1].isalnum() or text[j - 1] in "_'."):
        j -= 1
    return j < i and text[j].isdigit()


INCLUDE_RE = re.compile(r'include\s*([<"])([^>"]*)[>"]')


def includes(text):
    """Yields (line, '<' or '"', header) for each #include that the preprocessor sees
    (outside `#if 0` blocks)."""
    stack = []  # per open #if: (skipping this branch, skipping around the #if)

    def skipping():
        return bool(stack) and stack[-1][0]

    for line, d in directives(text):
        word = re.match(r"\s*(\w*)", d).group(1)
        rest = d[len(word):].strip()
        if word in ("if", "ifdef", "ifndef"):
            outer = skipping()
            stack.append((outer or (word == "if" and rest == "0"), outer))
        elif word in ("elif", "elifdef", "elifndef"):
            if stack:
                stack[-1] = (stack[-1][1] or (word == "elif" and rest == "0"), stack[-1][1])
        elif word == "else":
            if stack:
                outer = stack[-1][1]
                stack[-1] = (outer or not stack[-1][0], outer)
        elif word == "endif":
            if stack:
                stack.pop()
        elif word == "include" and not skipping():
            m = INCLUDE_RE.match(d)
            if m:
                yield line, m.group(1), m.group(2)


def is_vulkan_header(header):
    return header.startswith("vulkan/") or header == "vulkan.h"


def check_sources(target, folder, root, graph, report):
    deps, vulkan, _ = graph[target]
    allowed = sorted(deps)
    for path in source_files(os.path.join(root, folder)):
        rel = os.path.relpath(path, root)
        with open(path, encoding="utf-8", errors="replace") as f:
            text = f.read()
        for line, kind, header in includes(text):
            if header.startswith("sylva/"):
                report.includes_checked += 1
                parts = header.split("/")
                module = parts[1] if len(parts) > 2 else None
                if module is None:
                    report.error(rel, line, target, f"includes {kind}{header}: a sylva/ header "
                                 "must be sylva/<module>/...")
                elif module != target and module not in deps:
                    why = "not a target of the graph" if module not in graph else \
                        f"not in {target}'s allowed list: {' '.join(allowed) or '(none)'}"
                    report.error(rel, line, target, f"includes sylva/{module}/ ({module} is {why})")
            elif kind == "<" and is_vulkan_header(header):
                report.includes_checked += 1
                if not vulkan:
                    report.error(rel, line, target, f"includes <{header}> ({target} is not marked "
                                 f"{VULKAN}: only such targets may include Vulkan headers)")


def source_files(folder):
    for dirpath, dirnames, filenames in os.walk(folder):
        dirnames.sort()
        for name in sorted(filenames):
            if name.endswith(SOURCE_EXTS):
                yield os.path.join(dirpath, name)


def code_only(text):
    """The text with comments and string and character literals blanked (newlines kept),
    so what is left is code and preprocessor lines."""
    out, i, n = [], 0, len(text)

    def blank(a, b):
        out.append(re.sub(r"[^\n]", " ", text[a:b]))

    while i < n:
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            blank(i, j)
            i = j
            continue
        if text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            blank(i, j)
            i = j
            continue
        c = text[i]
        if c == '"' or (c == "'" and not is_digit_separator(text, i)):
            j = skip_raw(text, i) if c == '"' and raw_prefix(text, i) else skip_quoted(text, i)
            blank(i, j)
            i = j
            continue
        out.append(c)
        i += 1
    return "".join(out)


VULKAN_CALL_RE = re.compile(r"\bvk[A-Z]\w*\s*\(")
VK_TYPE_RE = re.compile(r"(?<![\w])vk::\w+")


def check_code(folder, root, label, pattern, rule, report):
    """Reports every match of `pattern` in the code (not comments or strings) of the sources
    under `folder`, `rule` naming what it broke."""
    for path in source_files(os.path.join(root, folder)):
        rel = os.path.relpath(path, root)
        with open(path, encoding="utf-8", errors="replace") as f:
            code = code_only(f.read())
        for m in pattern.finditer(code):
            line = code.count("\n", 0, m.start()) + 1
            report.error(rel, line, label, rule(m.group(0).rstrip("( \t")))


def check_vulkan_use(root, config, report):
    folders = [(t, f) for t, f in sorted(config.folders.items()) if t != VULKAN_OWNER]
    folders += [("-", f) for f in config.call_extra]
    for target, folder in folders:
        if os.path.isdir(os.path.join(root, folder)):
            check_code(folder, root, target, VULKAN_CALL_RE,
                       lambda name: f"calls {name} (only {VULKAN_OWNER} calls Vulkan functions: "
                       f"add what is needed to renderer/{VULKAN_OWNER})", report)
    for folder in config.vk_type_free:
        if os.path.isdir(os.path.join(root, folder)):
            check_code(folder, root, "-", VK_TYPE_RE,
                       lambda name: f"names {name} (nothing under {folder}/ holds a Vulkan "
                       "object: renderers come from the renderer factory)", report)


# --- CMake -------------------------------------------------------------------------------

def strip_cmake_comments(text):
    """CMake text with comments (# ... and #[[ ... ]]) blanked, newlines kept."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if c == '"':
            j = i + 1
            while j < n and text[j] != '"':
                j += 2 if text[j] == "\\" else 1
            out.append(text[i:j + 1])
            i = j + 1
            continue
        if c == "#":
            m = re.match(r"#\[(=*)\[", text[i:])
            if m:
                close = "]" + m.group(1) + "]"
                j = text.find(close, i + m.end())
                j = n if j < 0 else j + len(close)
            else:
                j = text.find("\n", i)
                j = n if j < 0 else j
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
            continue
        out.append(c)
        i += 1
    return "".join(out)


LINK_CALL_RE = re.compile(r"\btarget_link_libraries\s*\(", re.IGNORECASE)
SYLVA_DEP_RE = re.compile(r"(?<![\w${])sylva(?:::|_)([A-Za-z0-9_]+)")
VULKAN_DEP_RE = re.compile(r"(?<![\w${])Vulkan::[A-Za-z0-9_]+")


def link_calls(text):
    """Yields (line, target name, [(line, argument)]) for each target_link_libraries call."""
    text = strip_cmake_comments(text)
    for m in LINK_CALL_RE.finditer(text):
        depth, j = 1, m.end()
        while j < len(text) and depth:
            depth += {"(": 1, ")": -1}.get(text[j], 0)
            j += 1
        args = []
        for a in re.finditer(r'"(?:\\.|[^"\\])*"|[^\s"]+', text[m.end():j - 1]):
            args.append((text.count("\n", 0, m.end() + a.start()) + 1, a.group(0).strip('"')))
        if args:
            yield text.count("\n", 0, m.start()) + 1, args[0][1], args[1:]


def module_of_cmake_target(name, config):
    if name in config.aliases:
        return config.aliases[name]
    m = re.fullmatch(r"sylva(?:::|_)([A-Za-z0-9_]+)", name)
    if m and m.group(1) in config.folders:
        return m.group(1)
    return None


def check_cmake(root, graph, config, report):
    # Each CMake file and the target whose folder owns it (None: a shared file).
    files = {}
    for target, folder in config.folders.items():
        if not os.path.isdir(os.path.join(root, folder)):
            continue
        own = os.path.join(folder, "CMakeLists.txt")
        if os.path.isfile(os.path.join(root, own)):
            files[own] = target
        shared = config.cmake.get(target)
        if shared:
            if os.path.isfile(os.path.join(root, shared)):
                files.setdefault(shared, None)
            else:
                report.error(shared, 1, target, "the CMake file that defines this target is missing")
        elif own not in files:
            report.error(own, 1, target, "target folder has no CMakeLists.txt")
    for rel, owner in sorted(files.items()):
        with open(os.path.join(root, rel), encoding="utf-8", errors="replace") as f:
            text = f.read()
        for line, name, args in link_calls(text):
            target = module_of_cmake_target(name, config) or owner
            if target is None:
                report.error(rel, line, name, "target_link_libraries for a target that belongs "
                             "to no module of the graph (add it to TARGET_ALIASES)")
                continue
            if target not in graph:
                continue
            deps, vulkan, _ = graph[target]
            allowed = " ".join(sorted(deps)) or "(none)"
            for arg_line, arg in args:
                for m in SYLVA_DEP_RE.finditer(arg):
                    report.links_checked += 1
                    module = m.group(1)
                    if module == target:
                        continue
                    if module not in deps:
                        why = "not a target of the graph" if module not in graph else \
                            f"not in {target}'s allowed list: {allowed}"
                        report.error(rel, arg_line, target,
                                     f"links {m.group(0)} ({module} is {why})")
                for m in VULKAN_DEP_RE.finditer(arg):
                    report.links_checked += 1
                    if not vulkan:
                        report.error(rel, arg_line, target, f"links {m.group(0)} ({target} is not "
                                     f"marked {VULKAN}: only such targets may link Vulkan)")


# --- folders -----------------------------------------------------------------------------

def check_folders(root, graph, config, report):
    for target, folder in sorted(config.folders.items()):
        if not os.path.isdir(os.path.join(root, folder)):
            line = graph[target][2] if target in graph else 1
            report.error(config.graph_file, line, target, f"target folder {folder}/ does not exist")
    owned = {os.path.normpath(f) for f in config.folders.values()}
    parents = sorted({os.path.dirname(os.path.normpath(f)) for f in config.folders.values()})
    for parent in parents:
        base = os.path.join(root, parent)
        if not os.path.isdir(base):
            continue
        for name in sorted(os.listdir(base)):
            rel = os.path.normpath(os.path.join(parent, name))
            path = os.path.join(root, rel)
            if not os.path.isdir(path) or rel in owned:
                continue
            evidence = None
            if os.path.isfile(os.path.join(path, "CMakeLists.txt")):
                evidence = os.path.join(rel, "CMakeLists.txt")
            else:
                first = next(source_files(path), None)
                if first:
                    evidence = os.path.relpath(first, root)
            if evidence:
                report.error(evidence, 1, "-", f"folder {rel}/ belongs to no target of the module "
                             "graph (add it to TARGET_FOLDERS and the module-graph block)")


# --- driver ------------------------------------------------------------------------------

def check(root, config=None):
    config = config or Config()
    report = Report()
    graph_path = os.path.join(root, config.graph_file)
    try:
        with open(graph_path, encoding="utf-8") as f:
            graph = parse_graph(f.read(), config.graph_file, report)
    except OSError as e:
        report.error(config.graph_file, 1, "-", f"cannot read the module graph: {e.strerror}")
        graph = None
    if graph is None:
        return report, 0
    check_graph(graph, config, report)
    check_folders(root, graph, config, report)
    for target, folder in sorted(config.folders.items()):
        if target in graph and os.path.isdir(os.path.join(root, folder)):
            check_sources(target, folder, root, graph, report)
    check_vulkan_use(root, config, report)
    check_cmake(root, graph, config, report)
    return report, len(graph)


def run(root, config=None, out=None):
    out = out or sys.stdout
    report, targets = check(root, config)
    lines = report.lines()
    for line in lines:
        print(line, file=out)
    if lines:
        print(f"module graph: {len(lines)} violation(s) ({targets} targets, "
              f"{report.includes_checked} includes checked)", file=out)
        return 1
    print(f"module graph: {targets} targets, {report.includes_checked} includes checked, "
          "all allowed", file=out)
    return 0


# --- self-test ---------------------------------------------------------------------------

def write(root, rel, text):
    path = os.path.join(root, rel)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)


SMALL_GRAPH = """# Rules
Some prose; ```module-graph in the middle of a line is not a fence.

```module-graph
model:                     # no Vulkan
vk: vulkan                 # the only Vulkan user
render: vk model vulkan
api: model                 # no Vulkan, no renderer
app: api render model vk
```
"""
SMALL_FOLDERS = {"model": "renderer/model", "vk": "renderer/vk", "render": "renderer/render",
                 "api": "server/api", "app": "server/app"}
SMALL_CMAKE = {"api": "server/CMakeLists.txt", "app": "server/CMakeLists.txt"}

CLEAN_MODEL = """#include "sylva/model/a.h"
// #include "sylva/render/r.h"  (a comment, not an include)
/* #include <vulkan/vulkan.h>
   #include "sylva/vk/context.h" */
#include <vector>
#include "local.h"
static const char* s = "#include <vulkan/vulkan.h>";
static const char* raw = R"x(
#include "sylva/render/in_a_raw_string.h"
)x";
static const char q = '"';
static const long big = 1'000'000;
#if 0
#include "sylva/render/disabled.h"
#else
#include "sylva/model/b.h"
#endif
"""
CLEAN_CMAKE = {
    "renderer/model/CMakeLists.txt": "add_library(sylva_model STATIC src/a.cpp)\n"
        "target_link_libraries(sylva_model\n  PUBLIC glm::glm  # not sylva::render: a comment\n"
        "  #[[ nor\n  Vulkan::Vulkan ]])\n",
    "renderer/vk/CMakeLists.txt": "target_link_libraries(sylva_vk PUBLIC Vulkan::Vulkan)\n",
    "renderer/render/CMakeLists.txt": "target_link_libraries(sylva_render\n"
        "  PUBLIC sylva::vk  # the context\n  sylva::model\n  PRIVATE Vulkan::Vulkan)\n",
    "server/CMakeLists.txt": "target_link_libraries(sylva_api PUBLIC sylva::model PRIVATE x::y)\n"
        "target_link_libraries(sylva_app PUBLIC sylva::api sylva::render\n  sylva::vk)\n"
        "target_link_libraries(sylva PRIVATE sylva_app CLI11::CLI11)\n",
}


def make_small_tree(root):
    write(root, "CONTRIBUTING.md", SMALL_GRAPH)
    write(root, "renderer/model/src/a.cpp", CLEAN_MODEL)
    write(root, "renderer/model/include/sylva/model/a.h", "#pragma once\n#include <cstdint>\n")
    write(root, "renderer/vk/src/context.cpp", "#include <vulkan/vulkan.h>\n#include \"sylva/vk/c.h\"\n")
    write(root, "renderer/render/src/r.cpp", "#include \"sylva/vk/c.h\"\n#include <vulkan/vulkan.h>\n"
          "#  include \"sylva/model/a.h\"\n")
    write(root, "server/api/src/api.cpp", "#include \"sylva/model/a.h\"\n#include \"sylva/api/x.h\"\n")
    write(root, "server/app/main.cpp", "#include \"sylva/api/x.h\"\n#include \"sylva/render/r.h\"\n"
          "#include \"commands.h\"\n")
    write(root, "server/app/README.txt", "not a source\n")
    write(root, "renderer/empty/notes.md", "no CMakeLists, no sources: not a module\n")
    for rel, text in CLEAN_CMAKE.items():
        write(root, rel, text)


def self_test():
    failures = []

    def expect(cond, what):
        if not cond:
            failures.append(what)

    config = Config(SMALL_FOLDERS, SMALL_CMAKE, {"sylva": "app"}, call_extra=("tests",),
                    vk_type_free=("server",))
    with tempfile.TemporaryDirectory(prefix="module-graph-") as root:
        make_small_tree(root)
        out = io.StringIO()
        rc = run(root, config, out)
        expect(rc == 0, f"clean tree: exit {rc}, expected 0; printed:\n{out.getvalue()}")
        expect(out.getvalue() == "module graph: 5 targets, 11 includes checked, all allowed\n",
               f"clean tree summary: {out.getvalue()!r}")

        # The forbidden things, each in its own file or line.
        # (1'000 is a number: read as a character literal, the /* after it would hide line 3.)
        write(root, "server/api/src/bad.cpp", "#include <string>\n"
              "static const int n = 1'000 + sizeof(\"'/*\");\n#include \"sylva/render/r.h\"\n")
        write(root, "renderer/model/src/gpu.cpp", "// fine /* not a block comment\n"
              "#include <vulkan/vulkan_core.h>\n")
        write(root, "renderer/model/include/sylva/model/v.hpp", "#include <vulkan.h>\n")
        write(root, "server/CMakeLists.txt", CLEAN_CMAKE["server/CMakeLists.txt"] +
              "target_link_libraries(sylva_api\n  PUBLIC sylva::model\n"
              "  PRIVATE $<BUILD_INTERFACE:sylva::vk> Vulkan::Vulkan)\n")
        write(root, "renderer/model/CMakeLists.txt", CLEAN_CMAKE["renderer/model/CMakeLists.txt"] +
              "target_link_libraries(sylva_model PRIVATE sylva_api)\n")
        write(root, "server/extra/thing.cpp", "int x;\n")
        write(root, "renderer/mystery/CMakeLists.txt", "add_library(m STATIC m.cpp)\n")
        write(root, "server/app/main2.cpp", "#include \"sylva/nosuch/y.h\"\n")
        # Vulkan calls outside vk (a comment, a string and PFN_vkCmdDraw are not calls), in
        # a target and in tests/; vk:: named under server/ (checked: the config switches it on).
        write(root, "renderer/render/src/calls.cpp", "// vkCmdDraw(cmd) in a comment\n"
              "static const char* s = \"vkQueueSubmit(q)\";\nPFN_vkCmdDraw f;\n"
              "void g() { vkGetPhysicalDeviceFormatProperties (p, f, &fp); }\n")
        write(root, "renderer/vk/src/fine.cpp", "void h() { vkCmdDraw(c, 3, 1, 0, 0); }\n")
        write(root, "tests/unit/t.cpp", "int t() { return vkDeviceWaitIdle(d); }\n")
        write(root, "server/api/src/ctx.cpp", "/* vk::Context in a comment */\n"
              "std::unique_ptr<sylva::vk::Context> c;\n")
        out = io.StringIO()
        rc = run(root, config, out)
        printed = out.getvalue().splitlines()
        expect(rc == 1, f"bad tree: exit {rc}, expected 1")
        wanted = [
            "server/api/src/bad.cpp:3: api: includes sylva/render/ (render is not in api's "
            "allowed list: model)",
            "renderer/model/src/gpu.cpp:2: model: includes <vulkan/vulkan_core.h> (model is "
            "not marked vulkan: only such targets may include Vulkan headers)",
            "renderer/model/include/sylva/model/v.hpp:1: model: includes <vulkan.h>",
            "server/CMakeLists.txt:7: api: links sylva::vk (vk is not in api's allowed list: model)",
            "server/CMakeLists.txt:7: api: links Vulkan::Vulkan (api is not marked vulkan",
            "renderer/model/CMakeLists.txt:6: model: links sylva_api (api is not in model's "
            "allowed list: (none))",
            "server/extra/thing.cpp:1: -: folder server/extra/ belongs to no target",
            "renderer/mystery/CMakeLists.txt:1: -: folder renderer/mystery/ belongs to no target",
            "server/app/main2.cpp:1: app: includes sylva/nosuch/ (nosuch is not a target of the graph)",
            "renderer/render/src/calls.cpp:4: render: calls vkGetPhysicalDeviceFormatProperties "
            "(only vk calls Vulkan functions",
            "tests/unit/t.cpp:1: -: calls vkDeviceWaitIdle",
            "server/api/src/ctx.cpp:2: -: names vk::Context (nothing under server/",
        ]
        for w in wanted:
            expect(any(p.startswith(w) for p in printed), f"not reported: {w}")
        expect(len(printed) == len(wanted) + 1,
               f"bad tree: {len(printed) - 1} violations, expected {len(wanted)}:\n" +
               "\n".join(printed))
        expect(printed and printed[-1].startswith("module graph: 12 violation(s)"),
               f"bad tree summary: {printed[-1] if printed else ''!r}")

    # A missing folder, an unknown dependency and a cycle in the graph itself.
    with tempfile.TemporaryDirectory(prefix="module-graph-") as root:
        make_small_tree(root)
        write(root, "CONTRIBUTING.md", SMALL_GRAPH.replace("model:    ", "model: app")
              .replace("api: model", "api: model ghost"))
        os.rename(os.path.join(root, "renderer/vk"), os.path.join(root, "vk-elsewhere"))
        out = io.StringIO()
        rc = run(root, config, out)
        printed = out.getvalue()
        expect(rc == 1, "broken graph: exit 0")
        for w in ["CONTRIBUTING.md:6: vk: target folder renderer/vk/ does not exist",
                  "CONTRIBUTING.md:8: api: dependency ghost is not a target of the graph",
                  "dependency cycle: "]:
            expect(w in printed, f"broken graph, not reported: {w}\n{printed}")

    # The real configuration (TARGET_FOLDERS, TARGET_CMAKE, `sylva`) on a clean tree, through
    # the command line.
    with tempfile.TemporaryDirectory(prefix="module-graph-") as root:
        write(root, "CONTRIBUTING.md", "```module-graph\n" + "\n".join(
            f"{t}: vulkan" if t == "vk" else f"{t}:" for t in TARGET_FOLDERS) + "\n```\n")
        for t, folder in TARGET_FOLDERS.items():
            write(root, f"{folder}/src/{t}.cpp", f"#include \"sylva/{t}/{t}.h\"\n")
            if t not in TARGET_CMAKE:
                write(root, f"{folder}/CMakeLists.txt",
                      f"target_link_libraries(sylva_{t} PRIVATE other::lib)\n")
        write(root, "server/CMakeLists.txt", "target_link_libraries(sylva PRIVATE CLI11::CLI11)\n")
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            rc = main(["--root", root])
        expect(rc == 0, f"real configuration, clean tree: exit {rc}:\n{out.getvalue()}")
        expect(out.getvalue().strip() == f"module graph: {len(TARGET_FOLDERS)} targets, "
               f"{len(TARGET_FOLDERS)} includes checked, all allowed",
               f"real configuration summary: {out.getvalue()!r}")

    for f in failures:
        print(f"module graph self-test FAILED: {f}")
    if failures:
        return 1
    print("module graph self-test: passed")
    return 0


def main(argv=None):
    default_root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--root", default=default_root,
                        help="repository root (default: the one holding this script)")
    parser.add_argument("--self-test", action="store_true",
                        help="check the checker on temporary fake trees")
    args = parser.parse_args(argv)
    if args.self_test:
        return self_test()
    if not os.path.isdir(args.root):
        print(f"module graph: --root {args.root} is not a folder")
        return 1
    return run(args.root, None)


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Check the one-way layering of fivebar-plan's #include graph.

Usage:  check_layers.py <project root>     check the tree, exit 1 on any violation
        check_layers.py --self-test        check the checker on a fake tree in a temp dir
Standard library only.  See RULES below for the table; change the table, not the code.
"""
import os, re, sys, tempfile

# --- The rules --------------------------------------------------------------------------
# Library groups an include can belong to (see lib_group()).
EMBEDDED = {"std-io", "system", "third-party", "yaml-cpp", "ipopt", "nlopt", "cli11"}  # Eigen only
HEAVY = {"yaml-cpp", "ipopt", "nlopt", "cli11"}
LAYERS = ["model", "trajectory", "planner", "control", "sim", "problems", "io", "report", "pipeline"]
# layer -> (layers it may include, library groups it may not include)
RULES = {
    "model":      ({"model"}, EMBEDDED),
    "trajectory": ({"model", "trajectory"}, EMBEDDED),
    "planner":    ({"model", "trajectory", "planner"}, HEAVY),
    "control":    ({"model", "control"}, EMBEDDED),
    "sim":        ({"model", "trajectory", "control", "sim"}, HEAVY),
    "problems":   ({"model", "trajectory", "planner", "problems"}, {"yaml-cpp", "cli11"}),
    "io":         ({"model", "trajectory", "io"}, {"ipopt", "nlopt", "cli11"}),
    "report":     (set(LAYERS) - {"pipeline"}, HEAVY),
    "pipeline":   (set(LAYERS), HEAVY),
    "apps":       (set(LAYERS) | {"apps"}, set()),
    "examples":   (set(LAYERS) | {"examples"}, set()),   # + public headers only, see check_include
}
# Library groups allowed only in some files of a layer: group -> (layer, where)
# where: "cpp" = the layer's .cpp files only; "private" = its .cpp and private headers.
ONLY_IN = {"ipopt": ("problems", "cpp"), "nlopt": ("problems", "cpp"), "yaml-cpp": ("io", "private")}
TOP_DIRS = set(LAYERS) | {"apps", "examples", "include", "tests", "bench", "scripts"}  # tests.. unchecked
SOURCE_EXT = (".hpp", ".cpp", ".h", ".hh", ".cc", ".cxx", ".ipp")

IO_HEADERS = {"iostream", "fstream", "cstdio", "ostream", "istream", "sstream", "filesystem",
              "stdio.h"}
STD_HEADERS = set("""algorithm any array atomic bit bitset cassert cctype cerrno cfenv cfloat charconv
chrono cinttypes climits clocale cmath codecvt complex condition_variable csetjmp csignal cstdarg
cstddef cstdint cstdlib cstring ctime cuchar cwchar cwctype deque exception execution forward_list
functional future initializer_list iomanip ios iosfwd iterator limits list locale map memory
memory_resource mutex new numeric optional queue random ratio regex scoped_allocator set shared_mutex
stack stdexcept streambuf string string_view system_error thread tuple type_traits typeindex typeinfo
unordered_map unordered_set utility valarray variant vector assert.h math.h stddef.h stdint.h
stdlib.h string.h""".split())
LIB_PATTERNS = [  # (regex on the include name, group)
    (r"(unsupported/)?Eigen/", "eigen"), (r"yaml-cpp/", "yaml-cpp"),
    (r"coin(-or)?/|Ip[A-Z]\w*\.hpp$", "ipopt"), (r"nlopt\.h(pp)?$", "nlopt"),
    (r"CLI/|CLI11\.hpp$", "cli11"),
    (r"(unistd|fcntl|pthread|dlfcn|signal|errno|time)\.h$|sys/|arpa/|netinet/", "system"),
]
LIB_LABEL = {"std-io": "standard I/O", "system": "OS header", "third-party": "third-party", "eigen": "Eigen",
             "yaml-cpp": "yaml-cpp", "ipopt": "Ipopt", "nlopt": "nlopt", "cli11": "CLI11"}

INCLUDE_RE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')


def lib_group(name):
    if name in IO_HEADERS:
        return "std-io"
    if name in STD_HEADERS:
        return "std"
    for pattern, group in LIB_PATTERNS:
        if re.match(pattern, name):
            return group
    return "third-party"


def location(rel):
    """(layer, is_public) of a file path relative to the root, or (None, False)."""
    parts = rel.split("/")
    if parts[:2] == ["include", "fivebar"] and len(parts) > 3:
        return parts[2], True
    if len(parts) > 1 and parts[0] in TOP_DIRS - {"include"}:
        return parts[0], False
    return None, False


def includes(path):
    """Yield (line number, '<' or '"', name) for each live #include; skips // and /* */
    comments and #if 0 blocks (a plain comment stripper: no string-literal tricks)."""
    in_block, if0 = False, 0
    with open(path, encoding="utf-8", errors="replace") as f:
        for num, line in enumerate(f, 1):
            code = ""
            for tok in re.split(r"(/\*|\*/|//)", line):
                if in_block:
                    in_block = tok != "*/"
                elif tok == "//":
                    break
                else:
                    in_block, code = tok == "/*", code + (" " if tok == "/*" else tok)
            directive = re.match(r"\s*#\s*(\w+)\s*(\S*)", code)
            word = directive.group(1) if directive else ""
            if if0:
                if0 += {"if": 1, "ifdef": 1, "ifndef": 1, "endif": -1}.get(word, 0)
                if if0 == 1 and word in ("else", "elif"):
                    if0 = 0
                continue
            if word == "if" and directive.group(2) == "0":
                if0 = 1
                continue
            m = INCLUDE_RE.match(code)
            if m:
                yield num, m.group(1), m.group(2).strip()


def classify(root, src_rel, quote, name):
    """What an include refers to: ('layer', layer, is_public) or ('lib', group, None)."""
    parts = name.split("/")
    if parts[0] == "fivebar" and len(parts) > 2:
        return "layer", parts[1], True
    if quote == '"':
        local = os.path.normpath(os.path.join(root, os.path.dirname(src_rel), name))
        if os.path.isfile(local) and not os.path.relpath(local, root).startswith(".."):
            layer, public = location(os.path.relpath(local, root).replace(os.sep, "/"))
            if layer:
                return "layer", layer, public
        if len(parts) > 1 and parts[0] in TOP_DIRS - {"include"}:
            return "layer", parts[0], False
    elif parts[0] in LAYERS and os.path.isfile(os.path.join(root, name)):
        return "layer", parts[0], False
    return "lib", lib_group(name), None


def check_include(layer, rel, is_public, target):
    """The list of rules this include breaks (empty if fine)."""
    kind, what, target_public = target
    allowed, forbidden = RULES[layer]
    broken = []
    if kind == "layer":
        if what not in TOP_DIRS:
            broken.append(f"there is no layer '{what}'")
        elif what not in allowed:
            broken.append(f"{layer} may include only {', '.join(sorted(allowed))}")
        if is_public and not target_public:
            broken.append("a public header may include only public headers <fivebar/...>")
        elif layer == "examples" and not target_public and what != "examples":
            broken.append("examples build against the installed package: public headers only")
        elif (not target_public and what != layer and what in LAYERS
              and layer not in ("apps", "examples")):
            broken.append(f"a private header of {what} is {what}'s alone: make it public or move it")
        return broken
    if what in forbidden:
        broken.append(f"{LIB_LABEL[what]} is not allowed in {layer}"
                      + (" (Eigen and the standard library only)" if forbidden is EMBEDDED else ""))
    elif what in ONLY_IN and layer not in ("apps", "examples"):
        owner, where = ONLY_IN[what]
        ok = layer == owner and (rel.endswith(".cpp") or (where == "private" and not is_public))
        if not ok:
            broken.append(f"{LIB_LABEL[what]} only in {owner}/*.cpp"
                          + (f" and {owner}'s private headers" if where == "private" else ""))
    return broken


def is_build_tree(path):
    return os.path.isfile(os.path.join(path, "CMakeCache.txt"))


def walk(root, top):
    """Source files under root/top, skipping hidden directories and CMake build trees."""
    for dirpath, dirnames, filenames in os.walk(os.path.join(root, top)):
        dirnames[:] = sorted(d for d in dirnames if not d.startswith(".")
                             and not is_build_tree(os.path.join(dirpath, d)))
        for fn in sorted(filenames):
            if fn.endswith(SOURCE_EXT):
                yield os.path.relpath(os.path.join(dirpath, fn), root).replace(os.sep, "/")


def check_tree(root):
    """Return (violation lines, {layer: [files, includes]})."""
    errors, stats = [], {}
    tops = sorted(d for d in os.listdir(root) if os.path.isdir(os.path.join(root, d))
                  and not d.startswith(".") and not is_build_tree(os.path.join(root, d)))
    for fn in sorted(os.listdir(root)):
        if fn.endswith(SOURCE_EXT):
            errors.append(f"{fn}:1: source file at the project root: put it in a layer directory")
    for top in tops:
        if top not in TOP_DIRS:
            errors.extend(f"{rel}:1: directory {top}/ is not in the layer table "
                          f"(add it to RULES in tests/check_layers.py)" for rel in walk(root, top))
    files = [rel for top in tops if top in RULES or top == "include" for rel in walk(root, top)]
    for rel in files:
        layer, is_public = location(rel)
        if rel.startswith("include/") and layer is None:
            errors.append(f"{rel}:1: public header outside include/fivebar/<layer>/")
            continue
        if layer not in RULES or layer in ("apps", "examples") and is_public:
            errors.append(f"{rel}:1: include/fivebar/{layer}/ is not a layer in the table")
            continue
        if is_public and not os.path.isdir(os.path.join(root, layer)):
            errors.append(f"{rel}:1: public header of layer {layer}, which has no source "
                          f"directory {layer}/")
        st = stats.setdefault(layer, [0, 0])
        st[0] += 1
        for num, quote, name in includes(os.path.join(root, rel)):
            st[1] += 1
            target = classify(root, rel, quote, name)
            shown = f"{quote}{name}{'>' if quote == '<' else quote}"
            of = (f"{target[1]}, {'public' if target[2] else 'private'}" if target[0] == "layer"
                  else LIB_LABEL.get(target[1], "standard library"))
            errors.extend(f"{rel}:{num}: {layer} includes {shown} ({of}): {rule}"
                          for rule in check_include(layer, rel, is_public, target))
    return errors, stats


def self_test():
    good = {
        "model/robot.cpp": "#include <fivebar/model/robot.hpp>\n#include <Eigen/Dense>\n"
                           "#include <cmath>\n// #include <iostream>\n/* #include <fstream>\n"
                           "#include <fivebar/planner/plan.hpp> */\n#if 0\n#include <cstdio>\n#endif\n",
        "include/fivebar/model/robot.hpp": "#pragma once\n#include <Eigen/Core>\n#include <vector>\n",
        "include/fivebar/io/yaml_out.hpp": "#include <fivebar/model/robot.hpp>\n#include <string>\n",
        "io/text.hpp": "#include <yaml-cpp/yaml.h>\n#include <fivebar/io/yaml_out.hpp>\n",
        "io/text.cpp": '#include "io/text.hpp"\n#include <yaml-cpp/yaml.h>\n#include <fstream>\n',
        "problems/ipopt_adapter.cpp": '#include <coin/IpTNLP.hpp>\n#include <nlopt.hpp>\n'
                                      '#include "problems/solvers.hpp"\n',
        "pipeline/run.cpp": '#include <fivebar/sim/sim.hpp>\n#include <fivebar/io/path.hpp>\n',
        "apps/main.cpp": '#include <CLI/CLI.hpp>\n#include "apps/cli.hpp"\n#include "io/text.hpp"\n',
        "examples/demo.cpp": '#include <fivebar/planner/plan.hpp>\n#include "demo_util.hpp"\n',
        "examples/demo_util.hpp": "#include <iostream>\n",
        "tests/test_x.cpp": '#include "io/text.hpp"\n#include <gtest/gtest.h>\n',
        "build/CMakeCache.txt": "", "build/odd/CMakeCXXCompilerId.cpp": "#include <x.h>\n",
    }
    bad = {  # "file:line" that must be reported: (file contents, fragment of the broken rule)
        "model/kinematics.cpp:2": ("#include <cmath>\n#include <fivebar/planner/plan.hpp>\n",
                                   "model may include only model"),
        "sim/simulate.cpp:2": ("#include <fivebar/control/ctc.hpp>\n#include <fivebar/planner/plan.hpp>\n",
                               "sim may include only"),
        "include/fivebar/io/path.hpp:1": ("#include <yaml-cpp/yaml.h>\n", "yaml-cpp only in io/*.cpp"),
        "control/ctc.cpp:2": ("#include <Eigen/Core>\n#include <iostream>\n", "not allowed in control"),
        "include/fivebar/planner/check.hpp:2": ('#include <fivebar/model/robot.hpp>\n'
                                                '#include "planner/format.hpp"\n', "only public headers"),
        "problems/solvers.hpp:2": ("#pragma once\n#include <coin/IpTNLP.hpp>\n", "Ipopt only in problems/*.cpp"),
        "examples/peek.cpp:1": ('#include "io/text.hpp"\n', "installed package"),
        "report/plan_file.cpp:1": ("#include <CLI/CLI.hpp>\n", "CLI11 is not allowed"),
        "report/sim_files.cpp:1": ('#include "io/text.hpp"\n', "a private header of io is io's alone"),
        "include/fivebar/estimation/kf.hpp:1": ("\n", "not a layer"),
        "estimation/kf.cpp:1": ("\n", "not in the layer table"),
        "include/fivebar/trajectory/spline.hpp:1": ("\n", "no source directory"),
    }
    extra = ["planner/plan.cpp", "planner/format.hpp", "control/x.hpp", "include/fivebar/sim/sim.hpp",
             "apps/cli.hpp"]
    files = list(good.items()) + [(k.split(":")[0], v[0]) for k, v in bad.items()] + [(r, "") for r in extra]
    with tempfile.TemporaryDirectory() as root:
        for rel, text in files:
            os.makedirs(os.path.dirname(os.path.join(root, rel)), exist_ok=True)
            with open(os.path.join(root, rel), "w") as f:
                f.write(text)
        errors, _ = check_tree(root)
    def expected(e, where, frag): return e.startswith(where + ":") and frag in e
    problems = ["unexpected: " + e for e in errors if not any(expected(e, w, v[1]) for w, v in bad.items())]
    problems += ["not reported: " + w for w, v in bad.items() if not any(expected(e, w, v[1]) for e in errors)]
    for p in problems:
        print("self-test:", p)
    if problems:
        return 1
    print(f"self-test OK: {len(bad)} planted violations reported, {len(good)} good files clean")
    return 0


def main(argv):
    if argv[1:] == ["--self-test"]:
        return self_test()
    if len(argv) != 2 or not os.path.isdir(argv[1]):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    errors, stats = check_tree(argv[1])
    for e in errors:
        print(e)
    files, incs = sum(s[0] for s in stats.values()), sum(s[1] for s in stats.values())
    per = ", ".join(f"{k} {stats[k][0]}/{stats[k][1]}" for k in RULES if k in stats)
    status = f"{len(errors)} violation(s)" if errors else "OK"
    print(f"check_layers: {status}; {files} files, {incs} includes checked (files/includes: {per})")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

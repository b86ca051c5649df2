#!/usr/bin/python3
# Mutation testing of the project's correct kernels (issue 11): mutants made on the syntax
# tree (libclang, Debian's python3-clang-14; run with /usr/bin/python3, which sees it),
# compiled into one binary beside the real kernels, and judged by one campaign per family
# through the verifier's own claims. A mutant is killed when a claim of the kernel it
# mutates breaks, survived when none does, stillborn when it does not compile, and
# equivalent where tests/mutation/equivalent.json gives the argument.
#
#   tests/mutation/mutate.py --build build/default [--families triangle,sphere] \
#       [--cases 4000] [--sample 20] [--out DIR]
#
# writes DIR/mutation.json (every mutant, its fate and the claim that killed it) and
# DIR/mutation.md (the score per family and operator, and every survivor).
#
# The operators (issue 11): relational boundary (< <=, > >=), negated condition (if and ?:
# conditions, == !=), deleted condition (an operand of && or ||), deleted early return
# (an if whose branch returns, without else), min and max exchanged, a flipped sign (binary
# + -, += -=, a unary minus dropped), a constant replaced (a nonzero literal by 0, a zero
# by 1e-6; an exact test x == 0 by the epsilon test |x| < 1e-6), swapped outputs
# (neighbouring members of a braced result, neighbouring arguments of the header's own
# functions), and outputs moved after the kernel returns (t one ULP up or down, t times
# 1 + 16 eps, the first two barycentrics exchanged).
#
# Code the correct kernel never runs is not mutated: branches of `if constexpr` and of ?:
# whose condition compares a defect switch (a non-type template parameter) with an
# enumerator, where the switch's default decides them; for-loop headers and subscripts
# (out-of-range reads are undefined behaviour, not floating-point defects).
import argparse
import fnmatch
import json
import os
import random
import re
import shutil
import subprocess
import sys
import time

import clang.cindex as ci

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
K = ci.CursorKind
# Cursor kinds newer than the binding's table (libclang 14 reports some the Python side
# does not name): registered nameless, so that walking over them works.
for _id in range(1000):
    try:
        K.from_id(_id)
    except ValueError:
        K(_id)
NS = "::rayrobust::kernels::mutants"


def families_in_order():
    """The families of cmake/Families.cmake, in order."""
    out = []
    for line in open(os.path.join(ROOT, "cmake", "Families.cmake")):
        if line.startswith("rayrobust_family("):
            out.append(line[len("rayrobust_family("):].replace(")", " ").split()[0])
    return out


# --- Reading the kernels ---------------------------------------------------------------


class Source:
    """One kernel header: its bytes, and the offsets of libclang cursors in it."""

    def __init__(self, path):
        self.path = path
        self.data = open(path, "rb").read()

    def text(self, s, e):
        return self.data[s:e].decode()

    def line_of(self, off):
        return self.data.count(b"\n", 0, off) + 1


def parse(path):
    idx = ci.Index.create()
    tu = idx.parse(path, args=["-x", "c++", "-std=c++20", "-I" + os.path.join(ROOT, "src")])
    errors = [d for d in tu.diagnostics if d.severity >= ci.Diagnostic.Error]
    if errors:
        sys.exit("mutate.py: libclang cannot read %s: %s" % (path, errors[0]))
    return tu


def walk(c):
    yield c
    for ch in c.get_children():
        yield from walk(ch)


def header_functions(tu):
    """Function definitions in namespace rayrobust::kernels (not ::wrong), by file and name."""
    out = {}

    def visit(c, names):
        for ch in c.get_children():
            if ch.kind == K.NAMESPACE:
                visit(ch, names + [ch.spelling])
            elif (ch.kind in (K.FUNCTION_TEMPLATE, K.FUNCTION_DECL) and ch.is_definition()
                  and names == ["rayrobust", "kernels"]):
                out.setdefault(ch.location.file.name, {}).setdefault(ch.spelling, []).append(ch)

    visit(tu.cursor, [])
    return out


def variant_entries(tu, variants_path):
    """The correct variants of a variants header: (name, macro, kernel, claims, type)."""
    out = []
    for c in walk(tu.cursor):
        if c.kind != K.VAR_DECL or c.location.file is None:
            continue
        if c.location.file.name != variants_path or not c.spelling.endswith("_variants"):
            continue
        if "wrong" in c.spelling:
            continue
        init = [ch for ch in c.get_children() if ch.kind == K.INIT_LIST_EXPR]
        if not init:
            continue
        for entry in init[0].get_children():
            toks = [t.spelling for t in entry.get_tokens()]
            # { "family.name" , MACRO ( kernel ) , claims }
            if len(toks) < 9 or toks[0] != "{" or not toks[3].startswith("RAYROBUST_"):
                sys.exit("mutate.py: cannot read the entry %s of %s" % (" ".join(toks), c.spelling))
            out.append({"name": toks[1].strip('"'), "macro": toks[3], "kernel": toks[5],
                        "claims": toks[-2], "list": c.spelling})
    return out


def reachable(fn_cursor, functions):
    """The header's functions the kernel calls, itself included, in source order."""
    seen, todo = set(), [fn_cursor.spelling]
    while todo:
        name = todo.pop()
        if name in seen or name not in functions:
            continue
        seen.add(name)
        for f in functions[name]:
            for c in walk(f):
                if c.kind in (K.OVERLOADED_DECL_REF, K.DECL_REF_EXPR) and c.spelling in functions:
                    todo.append(c.spelling)
    fs = [f for n in seen for f in functions[n]]
    return sorted(fs, key=lambda f: f.extent.start.offset)


def references(fns, names):
    """Offsets where the copied functions are named unqualified (to be qualified)."""
    offs = set()
    for f in fns:
        body = [ch for ch in f.get_children() if ch.kind == K.COMPOUND_STMT]
        for b in body:
            for c in walk(b):
                if c.kind not in (K.OVERLOADED_DECL_REF, K.DECL_REF_EXPR) or c.spelling not in names:
                    continue
                toks = list(c.get_tokens())
                if toks and toks[0].spelling == c.spelling:
                    offs.add(toks[0].extent.start.offset)
    return offs


# --- Sites -------------------------------------------------------------------------------

SKIP_PARENTS = (K.FOR_STMT,)


def strip(c):
    while c.kind in (K.UNEXPOSED_EXPR, K.PAREN_EXPR):
        ch = list(c.get_children())
        if len(ch) != 1:
            break
        c = ch[0]
    return c


def compile_time_truth(cond):
    """True or False where `cond` compares a defect switch with an enumerator, else None."""
    c = strip(cond)
    if c.kind != K.BINARY_OPERATOR:
        return None
    kids = [strip(k) for k in c.get_children()]
    if len(kids) != 2:
        return None
    op = operator_token(c)
    if op not in ("==", "!="):
        return None
    param = enumer = None
    for k in kids:
        if k.kind != K.DECL_REF_EXPR or k.referenced is None:
            return None
        if k.referenced.kind == K.TEMPLATE_NON_TYPE_PARAMETER:
            param = k.referenced
        elif k.referenced.kind == K.ENUM_CONSTANT_DECL:
            enumer = k.referenced.spelling
    if param is None or enumer is None:
        return None
    default = [t.spelling for t in param.get_tokens()]
    if "=" not in default:
        return None
    equal = default[-1] == enumer
    return equal if op == "==" else not equal


def operator_tok(c):
    """The operator token of a binary expression: the first after its left operand."""
    kids = list(c.get_children())
    if not kids:
        return None
    end = kids[0].extent.end.offset
    for t in c.get_tokens():
        if t.extent.start.offset >= end:
            return t
    return None


def operator_token(c):
    t = operator_tok(c)
    return t.spelling if t is not None else None


class Sites:
    """Every mutation of one function's body, as edits on the header's bytes."""

    def __init__(self, fn, src, copied):
        self.fn, self.src, self.copied = fn, src, copied
        self.out = []  # (op, description, offset, edits)
        self.count = {}

    def add(self, op, what, off, edits):
        k = self.count.get(op, 0)
        self.count[op] = k + 1
        self.out.append({"op": op, "what": what, "offset": off, "edits": edits, "k": k})

    def rng(self, c):
        return c.extent.start.offset, c.extent.end.offset

    def visit(self, c, live=True):
        kind = c.kind
        if kind == K.BINARY_OPERATOR and compile_time_truth(c) is not None:
            return  # a defect switch compared with an enumerator: fixed for the kernel
        if kind == K.FOR_STMT:
            kids = list(c.get_children())
            if kids:
                self.visit(kids[-1], live)  # the body only
            return
        if kind == K.ARRAY_SUBSCRIPT_EXPR:
            kids = list(c.get_children())
            if kids:
                self.visit(kids[0], live)
            return
        if kind == K.IF_STMT:
            self.visit_if(c, live)
            return
        if kind == K.CONDITIONAL_OPERATOR:
            kids = list(c.get_children())
            truth = compile_time_truth(kids[0])
            if truth is None:
                self.negate(kids[0], "?: condition")
                for k in kids:
                    self.visit(k, live)
            else:
                self.visit(kids[1] if truth else kids[2], live)
            return
        if kind == K.BINARY_OPERATOR:
            self.binary(c)
        elif kind == K.COMPOUND_ASSIGNMENT_OPERATOR:
            t = operator_tok(c)
            if t is not None and t.spelling in ("+=", "-="):
                other = "-=" if t.spelling == "+=" else "+="
                self.add("sign", "%s to %s" % (t.spelling, other), t.extent.start.offset,
                         [(t.extent.start.offset, t.extent.end.offset, [other])])
        elif kind == K.UNARY_OPERATOR:
            toks = list(c.get_tokens())
            if toks and toks[0].spelling == "-":
                s = toks[0].extent.start.offset
                self.add("sign", "unary minus dropped", s, [(s, toks[0].extent.end.offset, [""])])
        elif kind == K.FLOATING_LITERAL or kind == K.INTEGER_LITERAL:
            self.literal(c)
        elif kind == K.CALL_EXPR:
            self.call(c)
        elif kind == K.INIT_LIST_EXPR:
            self.init_list(c)
        for ch in c.get_children():
            self.visit(ch, live)

    def visit_if(self, c, live):
        toks = [t.spelling for t in c.get_tokens()][:2]
        kids = list(c.get_children())
        exprs = [k for k in kids if k.kind.is_expression()]
        if not exprs:
            return
        cond = exprs[0]
        branches = kids[kids.index(cond) + 1:]
        if toks[1:] == ["constexpr"]:
            truth = compile_time_truth(cond)
            if truth is None:
                for b in branches:
                    self.visit(b, live)
            elif truth:
                self.visit(branches[0], live)
            elif len(branches) > 1:
                self.visit(branches[1], live)
            return
        self.negate(cond, "if condition")
        if len(branches) == 1 and any(x.kind == K.RETURN_STMT for x in walk(branches[0])):
            s, e = self.rng(c)
            self.add("delete_return", "early return deleted", s, [(s, e, ["{}"])])
        self.visit(cond, live)
        for b in branches:
            self.visit(b, live)

    def negate(self, cond, what):
        s, e = self.rng(cond)
        self.add("negate", what + " negated", s, [(s, s, ["!("]), (e, e, [")"])])

    def binary(self, c):
        t = operator_tok(c)
        if t is None:
            return
        op, s, e = t.spelling, t.extent.start.offset, t.extent.end.offset
        swap = {"<": "<=", "<=": "<", ">": ">=", ">=": ">"}
        if op in swap:
            self.add("relational", "%s to %s" % (op, swap[op]), s, [(s, e, [swap[op]])])
        elif op in ("==", "!="):
            other = "!=" if op == "==" else "=="
            self.add("negate", "%s to %s" % (op, other), s, [(s, e, [other])])
        elif op in ("&&", "||"):
            a, b = list(c.get_children())[:2]
            # An operand fixed by a defect switch at its neutral value (false for ||, true
            # for &&) is no condition of the kernel's: deleting it changes nothing.
            neutral = op == "&&"
            if compile_time_truth(b) is not neutral:
                self.add("delete_condition", "right operand of %s deleted" % op, s,
                         [(a.extent.end.offset, b.extent.end.offset, [""])])
            if compile_time_truth(a) is not neutral:
                self.add("delete_condition", "left operand of %s deleted" % op, s,
                         [(a.extent.start.offset, b.extent.start.offset, [""])])
        elif op in ("+", "-"):
            other = "-" if op == "+" else "+"
            self.add("sign", "binary %s to %s" % (op, other), s, [(s, e, [other])])

    def literal(self, c):
        toks = list(c.get_tokens())
        if not toks:
            return
        t = toks[0]
        text = t.spelling
        try:
            value = float(text.rstrip("fFlLuU")) if c.kind == K.FLOATING_LITERAL else int(text.rstrip("uUlL"), 0)
        except ValueError:
            return
        if c.kind == K.INTEGER_LITERAL and not self.in_cast(c):
            return
        s, e = t.extent.start.offset, t.extent.end.offset
        if value != 0:
            self.add("constant", "%s to 0" % text, s, [(s, e, ["0"])])
            return
        z = self.zero_comparison(c)
        if z is None:
            self.add("constant", "%s to 1e-6" % text, s, [(s, e, ["1e-6"])])
            return
        # An exact test against zero given a typical epsilon is written |x| < 1e-6 (as
        # Moller and Trumbore's published EPSILON test), not x == 1e-6, which swaps one
        # point of measure zero for another.
        node, other, op = z
        ns, ne = self.rng(node)
        os_, oe = self.rng(other)
        rep = ["(" if op == "==" else "!(", "std::abs(", ("src", os_, oe), ") < 1e-6)"]
        self.add("constant", "x %s 0 to %s|x| < 1e-6" % (op, "" if op == "==" else "not "), s,
                 [(ns, ne, rep)])

    def zero_comparison(self, lit):
        """The == or != comparison that the zero literal is an operand of (through casts and
        parentheses): (comparison, its other operand, operator), or None."""
        node = self.parents.get(lit.hash)
        while node is not None and node.kind in (K.UNEXPOSED_EXPR, K.PAREN_EXPR, K.CALL_EXPR,
                                                 K.CXX_FUNCTIONAL_CAST_EXPR):
            node = self.parents.get(node.hash)
        if node is None or node.kind != K.BINARY_OPERATOR:
            return None
        op = operator_token(node)
        kids = list(node.get_children())
        if op not in ("==", "!=") or len(kids) != 2:
            return None
        off = lit.extent.start.offset
        inside_left = kids[0].extent.start.offset <= off < kids[0].extent.end.offset
        return node, kids[1] if inside_left else kids[0], op

    def in_cast(self, lit):
        # An integer literal is a floating-point constant here only as T(n).
        parent = self.parents.get(lit.hash)
        while parent is not None and parent.kind in (K.UNEXPOSED_EXPR, K.PAREN_EXPR):
            parent = self.parents.get(parent.hash)
        if parent is None or parent.kind not in (K.CALL_EXPR, K.UNEXPOSED_EXPR):
            return False
        kids = list(parent.get_children())
        return bool(kids) and kids[0].kind == K.TYPE_REF

    def call(self, c):
        name = c.spelling
        toks = list(c.get_tokens())
        if name in ("min", "max", "fmin", "fmax"):
            other = {"min": "max", "max": "min", "fmin": "fmax", "fmax": "fmin"}[name]
            for t in toks:
                if t.spelling == name:
                    s, e = t.extent.start.offset, t.extent.end.offset
                    self.add("min_max", "%s to %s" % (name, other), s, [(s, e, [other])])
                    break
        elif name in self.copied:
            args = [a for a in c.get_children()][1:]
            self.swaps(args, "arguments of " + name)

    def init_list(self, c):
        kids = list(c.get_children())
        if len(kids) < 2:
            return
        start = 1 if strip(kids[0]).kind == K.CXX_BOOL_LITERAL_EXPR else 0
        self.swaps(kids[start:], "members of the result")

    def swaps(self, items, what):
        for a, b in zip(items, items[1:]):
            ta = self.src.text(*self.rng(a))
            tb = self.src.text(*self.rng(b))
            if ta == tb:
                continue
            sa, ea = self.rng(a)
            sb, eb = self.rng(b)
            self.add("swap", "%s exchanged (%s, %s)" % (what, ta, tb), sa,
                     [(sa, ea, [("src", sb, eb)]), (sb, eb, [("src", sa, ea)])])

    def run(self):
        self.parents = {}
        for c in walk(self.fn):
            for ch in c.get_children():
                self.parents[ch.hash] = c
        body = [ch for ch in self.fn.get_children() if ch.kind == K.COMPOUND_STMT]
        for b in body:
            self.visit(b)
        return self.out


# --- Mutants as source -------------------------------------------------------------------


class Qualified:
    """The header's bytes with the copied functions' references qualified, and the map of
    original offsets into it (qualification only inserts)."""

    def __init__(self, src, inserts):
        self.src = src
        self.inserts = sorted(inserts)  # (offset, text)

    def shift(self, off, include_at):
        n = 0
        for o, t in self.inserts:
            if o < off or (include_at and o == off):
                n += len(t.encode())
            else:
                break
        return off + n

    def render(self, s, e, edits):
        """Bytes [s, e) of the header with the qualification inserts and `edits` applied."""
        pieces = [(o, o, [t]) for o, t in self.inserts if s <= o < e]
        pieces += [(a, b, r) for a, b, r in edits if s <= a and b <= e]
        pieces.sort(key=lambda p: (p[0], p[1] - p[0] != 0, p[1]))
        out, pos = [], s
        for a, b, rep in pieces:
            if a < pos:
                continue  # inside a range already replaced
            out.append(self.src.text(pos, a))
            for r in rep:
                if isinstance(r, tuple):
                    out.append(self.render(r[1], r[2], []))
                else:
                    out.append(r)
            pos = b
        out.append(self.src.text(pos, e))
        return "".join(out)


def enumerate_mutants(family, entries, tu):
    functions_by_file = header_functions(tu)
    mutants = []
    for v in entries:
        fn_file = None
        for path, fs in functions_by_file.items():
            if v["kernel"] in fs:
                fn_file = path
        if fn_file is None:
            sys.exit("mutate.py: no definition of %s for %s" % (v["kernel"], v["name"]))
        functions = functions_by_file[fn_file]
        kernel = functions[v["kernel"]][0]
        fns = reachable(kernel, functions)
        names = {f.spelling for f in fns}
        src = Source(fn_file)
        prefix = "@NS@::"
        qual = Qualified(src, [(o, prefix) for o in references(fns, names)])
        base = {"family": family, "variant": v["name"], "entry": v, "fns": fns, "qual": qual,
                "src": src, "kernel": kernel}
        for f in fns:
            for site in Sites(f, src, names).run():
                off = site["offset"]
                m = dict(base)
                m.update({"op": site["op"], "what": site["what"], "function": f.spelling,
                          "line": src.line_of(off), "edits": site["edits"], "output": None,
                          "id": "%s:%s:%s:%d" % (v["name"], f.spelling, site["op"], site["k"])})
                m["snippet"] = src.text(*line_range(src, off)).strip()
                mutants.append(m)
        outputs = ["t_ulp_up", "t_ulp_down", "t_scaled"]
        if family == "triangle":
            outputs.append("b_swapped")
        for o in outputs:
            m = dict(base)
            m.update({"op": "output", "what": o.replace("_", " "), "function": kernel.spelling,
                      "line": kernel.location.line, "edits": [], "output": o,
                      "id": "%s:%s:output:%s" % (v["name"], kernel.spelling, o), "snippet": o})
            mutants.append(m)
    return mutants


def line_range(src, off):
    s = src.data.rfind(b"\n", 0, off) + 1
    e = src.data.find(b"\n", off)
    return s, (e if e >= 0 else len(src.data))


def mutant_source(m, ns):
    """The copies of the kernel's functions in namespace `ns`, with the one mutation."""
    qual, src, kernel = m["qual"], m["src"], m["kernel"]
    out = []
    for f in m["fns"]:
        s, e = f.extent.start.offset, f.extent.end.offset
        edits = list(m["edits"]) if f.spelling == m["function"] else []
        if m["output"] and f == kernel:
            name_off = kernel.location.offset
            edits.append((name_off, name_off + len(kernel.spelling), [kernel.spelling + "_unmutated"]))
        out.append(qual.render(s, e, edits))
        if m["output"] and f == kernel:
            out.append(output_wrapper(m, qual))
    return "\n".join(out).replace("@NS@", ns)


def output_wrapper(m, qual):
    kernel = m["kernel"]
    body = [ch for ch in kernel.get_children() if ch.kind == K.COMPOUND_STMT][0]
    head = qual.render(kernel.extent.start.offset, body.extent.start.offset, [])
    targs = [c.spelling for c in kernel.get_children()
             if c.kind in (K.TEMPLATE_TYPE_PARAMETER, K.TEMPLATE_NON_TYPE_PARAMETER)]
    params = [c.spelling for c in kernel.get_children() if c.kind == K.PARM_DECL]
    call = kernel.spelling + "_unmutated" + ("<%s>" % ", ".join(targs) if targs else "")
    return "%s{\n  return ::rayrobust::mutation::shifted<::rayrobust::mutation::Output::%s>(%s(%s));\n}\n" % (
        head, m["output"], call, ", ".join(params))


def write_if_changed(path, text):
    if os.path.exists(path) and open(path).read() == text:
        return
    with open(path + ".new", "w") as f:
        f.write(text)
    os.replace(path + ".new", path)


def write_family(family, mutants, path):
    """One translation unit: every mutant in a namespace of its own, and their registration."""
    lines = ["// Generated by tests/mutation/mutate.py: mutants of the %s family's kernels." % family,
             '#include "rayrobust/kernels/extra_variants.hpp"',
             '#include "rayrobust/kernels/registry.hpp"',
             '#include "mutation/mutation_support.hpp"', ""]
    spans = {}
    for i, m in enumerate(mutants):
        ns = "%s::m%04d" % (NS, i)
        start = len(lines) + 1
        lines.append("namespace %s {" % ns[2:])
        lines.extend(mutant_source(m, ns).split("\n"))
        lines.append("}  // namespace %s" % ns[2:])
        spans[i] = (start, len(lines))
    lines.append("")
    lines.append("namespace rayrobust::kernels {")
    lines.append("namespace {")
    by_list = {}
    for i, m in enumerate(mutants):
        by_list.setdefault(m["entry"]["list"], []).append(i)
    for lst, idxs in by_list.items():
        lines.append("using V_%s = std::remove_cvref_t<decltype(%s[0])>;" % (lst, lst))
        lines.append("const V_%s %s_mutants[] = {" % (lst, lst))
        for i in idxs:
            m = mutants[i]
            e = m["entry"]
            start = len(lines) + 1
            lines.append('    {"%s", %s(%s::m%04d::%s), %s, "%s", "%s", ""},' % (
                m["name"], e["macro"], NS, i, e["kernel"], e["claims"], m["variant"],
                json.dumps(m["description"])[1:-1]))
            spans[i] = spans[i] + (start,)
        lines.append("};")
        lines.append("const AddVariants<V_%s> add_%s{%s_mutants};" % (lst, lst, lst))
    lines.append("}  // namespace")
    lines.append("}  // namespace rayrobust::kernels")
    write_if_changed(path, "\n".join(lines) + "\n")
    return spans


# --- Building and judging ----------------------------------------------------------------


def build(build_dir, target, log):
    p = subprocess.run(["cmake", "--build", build_dir, "--target", target],
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    with open(log, "w") as f:
        f.write(p.stdout)
    return p.returncode, p.stdout


def stillborn_of(output, path, spans):
    """The mutants a failed build's errors point into (lines of the generated file)."""
    bad = set()
    name = os.path.basename(path)
    for line in output.splitlines():
        m = re.match(r"(.*?):(\d+):\d+: (error|required from here)", line)
        if not m or os.path.basename(m.group(1)) != name:
            continue
        n = int(m.group(2))
        for i, sp in spans.items():
            if sp[0] <= n <= sp[1] or (len(sp) > 2 and n == sp[2]):
                bad.add(i)
    return bad


def campaign(binary, family_names, cases, seed, out_dir, timeout):
    os.makedirs(out_dir, exist_ok=True)
    globs = ",".join("%s.mutant.*" % f for f in family_names)
    cmd = [binary, "run", "--kernels", globs, "--include-wrong", "--cases", str(cases),
           "--seed", str(seed), "--no-maps", "-q", "-o", out_dir]
    t0 = time.time()
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                       timeout=timeout)
    return p.returncode, p.stdout, time.time() - t0


def fates(results_path):
    res = json.load(open(results_path))
    broken = {}
    for c in res["claims"]:
        # --include-wrong (which selects the mutants) also runs the deliberately wrong
        # policies, whose claims break for every kernel: only the kernel's own claims and
        # those of the correct policies judge a mutant.
        if "wrong" in c.get("policy", ""):
            continue
        if c["broken"] > 0:
            broken.setdefault(c["kernel"], []).append("%s (%s, %d of %d)" % (
                c["claim"], c["scalar"], c["broken"], c["tried"]))
    return broken


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--build", help="a configured build directory")
    ap.add_argument("--rescore", metavar="MUTATION_JSON",
                    help="apply tests/mutation/equivalent.json anew to a written mutation.json "
                         "(after adding reasons), without building or running anything")
    ap.add_argument("--families", default="*", help="comma-separated globs of families")
    ap.add_argument("--cases", type=int, default=4000, help="cases per class and scalar")
    ap.add_argument("--family-cases", default="",
                    help="FAMILY=N,...: cases per class and scalar for these families instead "
                         "(a family whose campaign is cheap can afford the rarer regions: the "
                         "near-overflow ones)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--sample", type=int, default=0,
                    help="at most this many mutants per family, drawn with --sample-seed")
    ap.add_argument("--sample-seed", type=int, default=1)
    ap.add_argument("--out", default=None, help="where mutation.json goes (default BUILD/mutation)")
    ap.add_argument("--timeout", type=int, default=3600, help="seconds per family's campaign")
    ap.add_argument("--check", action="store_true",
                    help="exit 1 if a family kills none of its mutants or half are stillborn")
    args = ap.parse_args()
    if args.rescore:
        return rescore(args.rescore)
    if not args.build:
        ap.error("--build is needed (or --rescore)")

    build_dir = os.path.abspath(args.build)
    gen_dir = os.path.join(build_dir, "mutation")
    out_dir = os.path.abspath(args.out or gen_dir)
    os.makedirs(out_dir, exist_ok=True)
    all_families = families_in_order()
    chosen = [f for f in all_families
              if any(fnmatch.fnmatch(f, g) for g in args.families.split(","))]
    if not chosen:
        sys.exit("mutate.py: --families %s matches none of %s" % (args.families, ", ".join(all_families)))
    report = {"seed": args.seed, "cases": args.cases, "sample": args.sample, "families": {}}
    family_cases = {}
    for item in filter(None, args.family_cases.split(",")):
        name, _, n = item.partition("=")
        if name not in all_families or not n.isdigit() or int(n) < 1:
            sys.exit("mutate.py: --family-cases: %r is not FAMILY=N with FAMILY one of %s"
                     % (item, ", ".join(all_families)))
        family_cases[name] = int(n)


    # Every family's file is written first (empty for those not chosen), so one build serves.
    per_family = {}
    for f in all_families:
        path = os.path.join(gen_dir, "%s_mutants.cpp" % f)
        if f not in chosen:
            write_if_changed(path, "// No mutants: tests/mutation/mutate.py did not choose %s.\n" % f)
            continue
        variants = os.path.join(ROOT, "src", "rayrobust", "kernels", "%s_variants.hpp" % f)
        tu = parse(variants)
        mutants = enumerate_mutants(f, variant_entries(tu, variants), tu)
        if args.sample and len(mutants) > args.sample:
            rnd = random.Random("%s:%d" % (f, args.sample_seed))
            mutants = sorted(rnd.sample(mutants, args.sample), key=lambda m: mutants.index(m))
        for i, m in enumerate(mutants):
            family_of_name = m["variant"].split(".")[0]
            m["name"] = "%s.mutant.%s.%04d" % (family_of_name, m["variant"].split(".", 1)[1], i)
            m["description"] = "%s: %s (%s, line %d)" % (m["op"], m["what"], m["function"], m["line"])
        per_family[f] = (path, mutants)

    # One build for every family: a mutant that does not compile is stillborn, and is left
    # out of the next attempt.
    t0 = time.time()
    stillborn = {f: set() for f in per_family}
    while True:
        spans = {}
        for f, (path, mutants) in per_family.items():
            live = [m for i, m in enumerate(mutants) if i not in stillborn[f]]
            spans[f] = write_family(f, live, path)
        log = os.path.join(gen_dir, "build.log")
        rc, output = build(build_dir, "rayrobust-mutants", log)
        if rc == 0:
            break
        any_bad = False
        for f, (path, mutants) in per_family.items():
            bad = stillborn_of(output, path, spans[f])
            live_index = [i for i, _ in enumerate(mutants) if i not in stillborn[f]]
            stillborn[f] |= {live_index[b] for b in bad}
            any_bad = any_bad or bool(bad)
        if not any_bad:
            sys.exit("mutate.py: the mutants do not build, and the errors point at no mutant: "
                     "see " + log)
    build_seconds = time.time() - t0
    report["build_seconds"] = round(build_seconds, 1)
    print("mutate.py: built %d mutants in %.0f s" % (
        sum(len(m) - len(stillborn[f]) for f, (_, m) in per_family.items()), build_seconds),
        flush=True)

    results = {}
    for f, (path, mutants) in per_family.items():
        stillborn_f = stillborn[f]
        live = [m for i, m in enumerate(mutants) if i not in stillborn_f]
        run_dir = os.path.join(out_dir, f + "_campaign")
        if os.path.isdir(run_dir):
            shutil.rmtree(run_dir)
        names = sorted({m["variant"].split(".")[0] for m in live})
        cases = family_cases.get(f, args.cases)
        rc, output, run_seconds = campaign(os.path.join(build_dir, "tests", "mutation", "rayrobust-mutants"),
                                           names, cases, args.seed, run_dir, args.timeout)
        if rc != 0:
            sys.exit("mutate.py: the %s mutants' campaign failed (%d):\n%s" % (f, rc, output[-2000:]))
        results[f] = fates(os.path.join(run_dir, "results.json")), run_seconds, cases
        print("mutate.py: %s campaign done in %.0f s" % (f, run_seconds), flush=True)

    # The reasons are read last, so that they can be written while the campaigns run.
    reasons = read_reasons()
    for f, (path, mutants) in per_family.items():
        stillborn_f = stillborn[f]
        broken, run_seconds, cases = results[f]
        rows = []
        for i, m in enumerate(mutants):
            row = {k: m[k] for k in ("id", "name", "variant", "op", "what", "function", "line", "snippet")}
            if i in stillborn_f:
                row["fate"] = "stillborn"
            elif m["name"] in broken:
                row["fate"] = "killed"
                row["broken"] = broken[m["name"]]
            else:
                row["fate"] = "survived"
                apply_reason(row, reasons)
            rows.append(row)
        report["families"][f] = {"mutants": rows, "campaign_seconds": round(run_seconds, 1),
                                 "cases": cases}
        print(summary_line(f, rows), flush=True)

    with open(os.path.join(out_dir, "mutation.json"), "w") as fh:
        json.dump(report, fh, indent=1)
    with open(os.path.join(out_dir, "mutation.md"), "w") as fh:
        fh.write(markdown(report))
    print("mutate.py: wrote %s" % os.path.join(out_dir, "mutation.json"))
    if args.check:
        failed = []
        for f, fam in report["families"].items():
            rows = fam["mutants"]
            if not any(r["fate"] == "killed" for r in rows):
                failed.append("%s: no mutant killed" % f)
            if 2 * sum(r["fate"] == "stillborn" for r in rows) >= len(rows):
                failed.append("%s: half or more of the mutants stillborn" % f)
        if failed:
            sys.exit("mutate.py --check: " + "; ".join(failed))


def read_reasons():
    reasons = {e["id"]: e for e in json.load(open(os.path.join(HERE, "equivalent.json")))}
    for e in reasons.values():
        if e.get("fate") not in ("equivalent", "survived") or not e.get("reason"):
            sys.exit("mutate.py: equivalent.json: %s needs a fate (equivalent, or survived with the "
                     "reason no claim sees it) and a reason" % e.get("id"))
    return reasons


def apply_reason(row, reasons):
    """A mutant no claim killed: its reason, if equivalent.json has one for this very line."""
    r = reasons.get(row["id"])
    if not r:
        return
    if r.get("snippet") and r["snippet"] != row["snippet"]:
        row["fate"] = "survived"
        row["reason"] = "stale reason (the code changed): " + r["reason"]
        return
    row["fate"] = r["fate"]
    row["reason"] = r["reason"]


def rescore(path):
    """Applies equivalent.json anew to a mutation.json (its killed and stillborn stay)."""
    report = json.load(open(path))
    reasons = read_reasons()
    for f, fam in report["families"].items():
        for row in fam["mutants"]:
            if row["fate"] in ("survived", "equivalent"):
                row["fate"] = "survived"
                row.pop("reason", None)
                apply_reason(row, reasons)
        print(summary_line(f, fam["mutants"]))
    with open(path, "w") as fh:
        json.dump(report, fh, indent=1)
    with open(os.path.join(os.path.dirname(path), "mutation.md"), "w") as fh:
        fh.write(markdown(report))


def score(rows):
    killed = sum(r["fate"] == "killed" for r in rows)
    counted = sum(r["fate"] in ("killed", "survived") for r in rows)
    return killed, counted


def summary_line(f, rows):
    k, n = score(rows)
    counts = {}
    for r in rows:
        counts[r["fate"]] = counts.get(r["fate"], 0) + 1
    return "%s: %d of %d non-equivalent mutants killed (%.1f%%); %s" % (
        f, k, n, 100.0 * k / n if n else 100.0, ", ".join("%s %d" % kv for kv in sorted(counts.items())))


def markdown(report):
    out = ["# Mutation score", "",
           "Campaign: seed %d, %d cases per class and scalar%s." % (
               report["seed"], report["cases"],
               "".join(", %s %d" % (f, fam["cases"]) for f, fam in report["families"].items()
                       if fam.get("cases", report["cases"]) != report["cases"]) +
               (", a sample of %d mutants per family" % report["sample"] if report["sample"] else "")),
           "", "| family | operator | mutants | stillborn | equivalent | killed | survived | score |",
           "|---|---|---|---|---|---|---|---|"]
    survivors = []
    for f, fam in report["families"].items():
        ops = {}
        for r in fam["mutants"]:
            ops.setdefault(r["op"], []).append(r)
        for op in sorted(ops) + ["all"]:
            rows = fam["mutants"] if op == "all" else ops[op]
            c = lambda fate: sum(r["fate"] == fate for r in rows)
            k, n = score(rows)
            out.append("| %s | %s | %d | %d | %d | %d | %d | %s |" % (
                f, "**all**" if op == "all" else op, len(rows), c("stillborn"), c("equivalent"),
                k, c("survived"), "%.1f%%" % (100.0 * k / n) if n else "-"))
        survivors += [r for r in fam["mutants"] if r["fate"] == "survived"]
    out += ["", "## Survivors", ""]
    for r in survivors:
        out.append("- `%s` (%s, line %d): %s%s" % (r["id"], r["what"], r["line"], r["snippet"],
                                                   " — " + r["reason"] if r.get("reason") else ""))
    if not survivors:
        out.append("None.")
    return "\n".join(out) + "\n"


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Writes every kernel in generated/ from the SymPy modules in codegen/.

    python3 codegen/generate.py              # regenerate generated/ in place
    python3 codegen/generate.py --check      # regenerate into a temporary folder, diff, exit 1 if stale

The committed kernels come from the SymPy version in codegen/SYMPY_VERSION (Debian 12's
python3-sympy): other versions print different, equally valid code, so both modes refuse
them with a message that names the versions (exit 77 for --check, which CTest reports as
skipped).
"""

import argparse
import difflib
import os
import pathlib
import sys
import tempfile

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import sympy as sp  # noqa: E402

import element_algebra as ea  # noqa: E402
import emit_cpp as cpp  # noqa: E402
from formulations import ALL as FORMULATIONS  # noqa: E402

PINNED_SYMPY = (HERE / "SYMPY_VERSION").read_text().strip()
SKIP = 77

EA, EI, eps0, kappa0 = sp.symbols("EA EI eps0 kappa0", real=True)
PARAMS = [ea.l, EA, EI, eps0, kappa0]
# A curved element's reference strains z0 (KernelInput::reference_strains), one per strain z.
REFERENCE = sp.symbols("zr0:16", real=True)
VARIANTS = ["Energy", "EnergyGradient", "EnergyGradientHessian", "StrainResiduals",
            "StrainResidualsJacobian"]
UPPER = [(i, j) for i in range(6) for j in range(i, 6)]


def camel(name):
    return "".join(part[:1].upper() + part[1:] for part in name.split("_"))


def signature(fname, variant):
    args = ["const Vector8& e", "const KernelInput& in"]
    if variant == "Strains":
        return f"void {fname}({', '.join(args + ['double* strains'])})"
    if variant.startswith("StrainResiduals"):
        args.append("double* residuals")
        if variant == "StrainResidualsJacobian":
            args.append("double* jacobian")
        return f"void {fname}({', '.join(args)})"
    if variant != "Energy":
        args.append("Vector8* gradient")
    if variant == "EnergyGradientHessian":
        args.append("Matrix8* hessian")
    return f"double {fname}({', '.join(args)})"


# Which stage-1 quantities each variant needs, and what it says it computes.
STAGES = {"Energy": ["energy"], "EnergyGradient": ["energy", "gradient"],
          "EnergyGradientHessian": ["energy", "gradient", "hessian"],
          "StrainResiduals": ["energy"], "StrainResidualsJacobian": ["energy", "gradient"],
          "Strains": ["energy"]}
WHAT = {"Energy": "Strain energy U(e).",
        "EnergyGradient": "Strain energy U(e) and its gradient dU/de (the internal force).",
        "EnergyGradientHessian": "Strain energy U(e), gradient dU/de (internal force) and "
                                 "Hessian d2U/de2 (tangent stiffness, symmetric).",
        "StrainResiduals": "Strain residuals r with U = |r|^2 / 2: r = L^T (z - z0), W = L L^T.",
        "StrainResidualsJacobian": "Strain residuals r (U = |r|^2 / 2) and dr/de, row-major "
                                   "(num_residuals x 8).",
        "Strains": "Strain measures z of every term, in order (num_residuals of them): at a "
                   "curved element's\nreference nodal vector e0, the reference strains z0 of "
                   "its Curved kernels."}


def variant_outputs(derivation, variant):
    if variant == "Strains":
        return list(derivation.strain_values)
    if variant.startswith("StrainResiduals"):
        outputs = list(derivation.residuals)
        if variant == "StrainResidualsJacobian":
            outputs += [v for row in derivation.residual_rows for v in row]
        return outputs
    outputs = [derivation.energy_local if variant == "EnergyGradientHessian" else derivation.energy]
    if variant == "EnergyGradient":
        outputs += list(derivation.grad)
    if variant == "EnergyGradientHessian":
        outputs += list(derivation.grad_local) + [derivation.hess[i, j] for i, j in UPPER]
    return outputs


class ScalarTargets:
    """Where a scalar kernel writes its outputs: its Eigen and array arguments."""
    gradient = staticmethod(lambda k: f"(*gradient)({k})")
    hessian = staticmethod(lambda a, b: f"(*hessian)({a}, {b})")
    residual = staticmethod(lambda n, i: f"residuals[{i}]")
    jacobian = staticmethod(lambda n, k: f"jacobian[{k}]")
    energy = "return energy;"


class BatchTargets:
    """Where a batched kernel writes its outputs, in one array `out` (see BATCH_REGISTRY_H):
    U, dU/de (8), d2U/de2 (64, column-major); or r (n), dr/de (n x 8, row-major)."""
    gradient = staticmethod(lambda k: f"out[{1 + k}]")
    hessian = staticmethod(lambda a, b: f"out[{9 + a + 8 * b}]")
    residual = staticmethod(lambda n, i: f"out[{i}]")
    jacobian = staticmethod(lambda n, k: f"out[{n + k}]")
    energy = "out[0] = energy;"


def write_outputs(body, derivation, variant, reduced, to=ScalarTargets):
    """Assigns the reduced outputs; rho-space derivatives are mapped to e by sign pattern."""
    if variant == "Strains":
        for i, v in enumerate(reduced):
            body.assign(f"strains[{i}]", v)
        return
    if variant.startswith("StrainResiduals"):
        n = len(derivation.residuals)
        for i in range(n):
            body.define(f"r{i}", reduced[i])
            body.raw(f"{to.residual(n, i)} = r{i};")
        if variant == "StrainResidualsJacobian":
            for i in range(n):
                for j in range(6):
                    body.define(f"dr{i}_{j}", reduced[n + 6 * i + j])
                for k, (j, sign) in enumerate(ea.E_TO_RHO):
                    body.raw(f"{to.jacobian(n, 8 * i + k)} = {'-' if sign < 0 else ''}dr{i}_{j};")
        return
    body.define("energy", reduced[0])
    if variant != "Energy":
        for i in range(6):
            body.define(f"g{i}", reduced[1 + i])
        for k, (i, s) in enumerate(ea.E_TO_RHO):
            body.raw(f"{to.gradient(k)} = {'-' if s < 0 else ''}g{i};")
    if variant == "EnergyGradientHessian":
        for n, (i, j) in enumerate(UPPER):
            body.define(f"h{i}{j}", reduced[7 + n])
        for a, (i, si) in enumerate(ea.E_TO_RHO):
            for b, (j, sj) in enumerate(ea.E_TO_RHO):
                name = f"h{min(i, j)}{max(i, j)}"
                body.raw(f"{to.hessian(a, b)} = {'-' if si * sj < 0 else ''}{name};")
    body.raw(to.energy)


def batch_outputs(derivation, variant):
    """Size of a batched kernel's `out` (in lanes)."""
    n = len(derivation.residuals)
    return {"Energy": 1, "EnergyGradient": 9, "EnergyGradientHessian": 73, "StrainResiduals": n,
            "StrainResidualsJacobian": 9 * n}[variant]


def elastic_kernel(module, rule, derivation, variant, curved=False, batch=False):
    """One variant of one formulation, as (name, (declaration, definition), op count); curved:
    the strains are measured from KernelInput::reference_strains (see curved_terms); batch:
    the same statements over lanes of elements (see BATCH_REGISTRY_H)."""
    outputs = variant_outputs(derivation, variant)
    strains = [d for stage in STAGES[variant] for d in derivation.strain_definitions[stage]]

    body = cpp.Body("V" if batch else "double")
    body.comment("Inputs")
    stages = derivation.hessian_stages if variant == "EnergyGradientHessian" else []
    later = [v for _, v in strains] + [v for _, _, defs in stages for _, v in defs]
    needed = set().union(*(sp.sympify(x).free_symbols for x in outputs + later))
    coordinates = [(s, v) for s, v in derivation.coordinate_definitions]
    needed |= set().union(set(), *(v.free_symbols for _, v in derivation.p_definitions + coordinates))
    for k, param in enumerate(PARAMS):
        if param in needed:
            body.raw(f"const V {param} = in[{k}];" if batch else f"const double {param} = in.{param};")
    for k, z0 in enumerate(REFERENCE):
        if z0 in needed:
            body.raw(f"const V {z0} = in[{len(PARAMS) + k}];" if batch
                     else f"const double {z0} = in.reference_strains[{k}];")
    coordinate = "e[{}]" if batch else "e({})"
    for r, v in zip(ea.rho, ea.RHO_OF_E):
        body.define(str(r), v.subs({ek: sp.Symbol(coordinate.format(k)) for k, ek in enumerate(ea.e)}))
    if coordinates:
        body.comment(derivation.coordinate_comment)
        for symbol, v in coordinates:
            body.define(str(symbol), v)
    body.comment("Strain inputs p: slope and r'' components at the quadrature points, or rho")
    reduced_p = cpp.cse_block(body, [v for _, v in derivation.p_definitions], prefix="c")
    for (symbol, _), v in zip(derivation.p_definitions, reduced_p):
        body.define(str(symbol), v)
    norms = [(s, v) for s, v in derivation.norm_definitions]
    for symbol, v in reversed(norms):  # only those this variant reads
        if symbol in needed:
            needed |= v.free_symbols
    norms = [(s, v) for s, v in norms if s in needed]
    if norms:
        body.comment("N = |r'|^2 at the points, rn = |r'|, nn = 1/N, n = 1/|r'| "
                     "(half-integer powers)")
        for symbol, v in norms:
            body.define(str(symbol), v)
    body.comment("Strains z, their first (J) and second (Z) derivatives with respect to p")
    reduced_strains = cpp.cse_block(body, [v for _, v in strains], prefix="s")
    for (symbol, _), v in zip(strains, reduced_strains):
        body.define(str(symbol), v)
    for comment, prefix, defs in stages:
        body.comment(comment)
        reduced_stage = cpp.cse_block(body, [v for _, v in defs], prefix=prefix,
                                      defined_later=[symbol for symbol, _ in defs])
        for (symbol, _), v in zip(defs, reduced_stage):
            body.define(str(symbol), v)
    body.comment("Quadratic forms in the strains")
    reduced = cpp.cse_block(body, outputs)
    body.comment("Outputs")
    write_outputs(body, derivation, variant, reduced, BatchTargets if batch else ScalarTargets)

    reads = ", reference_strains" if curved else (", eps0, kappa0" if module.USES_REFERENCE_STRAIN
                                                  and variant != "Strains" else "")
    fname = f"{camel(module.NAME)}{camel(rule)}{'Curved' if curved else ''}{variant}"
    if batch:
        doc = (f"{fname}, batched: the same operations on every lane of L::V "
               f"(out: {batch_outputs(derivation, variant)} entries).\n")
        sig = (f"template <typename L>\nvoid {fname}Batch(const typename L::V* e, "
               "const typename L::V* in, typename L::V* out)")
        body.lines.insert(0, "  using V = typename L::V;")
        return fname + "Batch", (cpp.documented_definition(sig, doc, body), None), body.flops
    doc = (f"{module.TITLE}, rule {rule} ({module.RULES[rule]}).\n"
           + ("Curved reference: strains measured from in.reference_strains (the Strains kernel "
              "at e0).\n" if curved else "") + f"{WHAT[variant]}\n"
           "e: nodal vector [r(0), r'(0), r(l), r'(l)] (Eq. 3-4); in: l"
           + ("" if variant == "Strains" else ", EA, EI") + reads + ".\n"
           + ("" if variant == "Energy" else "Outputs must not be null.\n"))
    return fname, cpp.function(signature(fname, variant), doc, body), body.flops


def curved_terms(module, rule):
    """The terms of a curved element: each strain z measured from its own reference value, a
    symbol read from KernelInput::reference_strains (in the order of Derivation.strain_values),
    instead of the straight element's constant z0."""
    terms, k = module.terms(rule, EA, EI, 0, 0), 0
    for term in terms:
        term.z0 = sp.Matrix(REFERENCE[k:k + term.W.rows])
        k += term.W.rows
    assert k <= len(REFERENCE)
    return terms


def formulation_files(module):
    """generated/<name>.h and .cc: every rule and variant of one formulation, for a straight
    and a curved reference, and the Strains kernel that gives a curved element its z0."""
    declarations, definitions, batch_definitions, entries = [], [], [], []

    def add(rule, derivation, variant, curved):
        fname, (decl, defn), n = elastic_kernel(module, rule, derivation, variant, curved)
        declarations.append(decl)
        definitions.append(defn)
        if variant in VARIANTS:
            batch_definitions.append(batch_kernel(rule, derivation, variant, curved))
        return fname, n

    def batch_kernel(rule, derivation, variant, curved):
        _, (definition, _), _ = elastic_kernel(module, rule, derivation, variant, curved, batch=True)
        return definition

    for rule in module.RULES:
        straight = ea.Derivation(module.terms(rule, EA, EI, eps0, kappa0))
        curved = ea.Derivation(curved_terms(module, rule))
        kinds = [list(zip(*[add(rule, derivation, variant, is_curved) for variant in VARIANTS]))
                 for derivation, is_curved in ((straight, False), (curved, True))]
        strains, _ = add(rule, straight, "Strains", False)
        entries.append((module, rule, kinds, strains, len(straight.residuals)))
    source = f"formulations/{module.NAME}.py"
    header = (cpp.BANNER.format(source=source) + "#pragma once\n\n"
              '#include "kernel_types.h"\n\nnamespace ancf::generated {\n\n'
              + "\n".join(declarations) + "\n}  // namespace ancf::generated\n")
    cc = (cpp.BANNER.format(source=source) + f'#include "{module.NAME}.h"\n\n#include <cmath>\n\n'
          "namespace ancf::generated {\n\n" + "\n".join(definitions)
          + "\n}  // namespace ancf::generated\n")
    batch = (cpp.BANNER.format(source=source) + "#pragma once\n\n"
             "// Included only by the per-ISA translation units of src/element (batch_kernels.h):\n"
             "// L is a lane type, L::V a double or a vector of doubles and L::Sqrt its square root.\n\n"
             "namespace ancf::generated {\n\n" + "\n".join(batch_definitions)
             + "\n}  // namespace ancf::generated\n")
    return {f"{module.NAME}.h": header, f"{module.NAME}.cc": cc, f"{module.NAME}_batch.h": batch}, entries


def load_files():
    """Mass matrix, consistent distributed load and the point-moment force: element_loads.h/.cc."""
    kernels = []

    body = cpp.Body()
    body.raw("const double m = rhoA * l;")
    M = ea.mass_matrix_per_unit_mass()
    m = sp.Symbol("m")
    for i in range(8):
        for j in range(8):
            code = cpp.to_cpp(m * M[i, j])
            body.flops += cpp.count_flops(code) if M[i, j] != 0 else 0
            body.raw(f"(*M)({i}, {j}) = {code};")
    kernels.append(cpp.function(
        "void MassMatrix(double l, double rhoA, Matrix8* M)",
        "Constant mass matrix M = int rho S^T S dV (Eq. 7-8) of an element of length l and\n"
        "mass per unit length rhoA. Asserted equal to Eq. 8 at generation time.", body))

    (qx, qy), Q = ea.distributed_load_vector()
    body = cpp.Body()
    for k in range(8):
        code = cpp.to_cpp(Q[k])
        body.flops += cpp.count_flops(code)
        body.raw(f"(*Q)({k}) = {code};")
    kernels.append(cpp.function(
        "void DistributedLoad(double l, double q_x, double q_y, Vector8* Q)",
        "Consistent generalized force int_0^l S^T q dx of a constant load q = (q_x, q_y) per\n"
        "unit length (gravity: q = rhoA g).", body))

    sx, sy, Mz = sp.symbols("s_x s_y M_z", real=True)
    phi = sp.atan2(sy, sx)
    Qm = sp.Matrix([Mz * sp.diff(phi, sx), Mz * sp.diff(phi, sy)]).applyfunc(sp.simplify)
    assert (Qm - Mz * sp.Matrix([-sy, sx]) / (sx**2 + sy**2)).applyfunc(sp.simplify) == sp.zeros(2, 1)
    J = Qm.jacobian([sx, sy])
    body = cpp.Body()
    body.raw("const double s_x = s(0);")
    body.raw("const double s_y = s(1);")
    reduced = cpp.cse_block(body, list(Qm) + list(J))
    body.comment("Outputs")
    for k in range(2):
        body.raw(f"(*Q)({k}) = {cpp.to_cpp(reduced[k])};")
        body.flops += cpp.count_flops(cpp.to_cpp(reduced[k]))
    for k in range(4):
        body.raw(f"(*Q_D_s)({k // 2}, {k % 2}) = {cpp.to_cpp(reduced[2 + k])};")
        body.flops += cpp.count_flops(cpp.to_cpp(reduced[2 + k]))
    kernels.append(cpp.function(
        "void PointMoment(const Eigen::Vector2d& s, double M_z, Eigen::Vector2d* Q, "
        "Eigen::Matrix2d* Q_D_s)",
        "Generalized force of a point moment M_z on a node's slope s = r': with the tangent\n"
        "angle phi = atan2(s_y, s_x) the virtual work is M_z dphi, so Q = M_z (-s_y, s_x)/|s|^2.\n"
        "Q_D_s = dQ/ds (it enters the tangent as -Q_D_s). Outputs must not be null.", body))

    source = "element_algebra.py"
    header = (cpp.BANNER.format(source=source) + "#pragma once\n\n"
              '#include "kernel_types.h"\n\nnamespace ancf::generated {\n\n'
              + "\n".join(k[0] for k in kernels) + "\n}  // namespace ancf::generated\n")
    cc = (cpp.BANNER.format(source=source) + '#include "element_loads.h"\n\n'
          "namespace ancf::generated {\n\n" + "\n".join(k[1] for k in kernels)
          + "\n}  // namespace ancf::generated\n")
    return {"element_loads.h": header, "element_loads.cc": cc}


# Benchmark-only references (benchmarks/kernel_alternatives_benchmark.cc), not in the registry:
# the same energy written directly in the 8 nodal coordinates (element_algebra.energy_in_e),
# gradient and Hessian by sympy.diff, one CSE over all 45 outputs. What the structured
# derivation is measured against. Expanding the energy polynomially first (sympy.expand) is
# not done: over 5 minutes for gerstmayr_irschik, and for chord_frame 2.5x the operations.
EXPANDED = [("gerstmayr_irschik", "gauss_5_3"), ("chord_frame", "exact")]


def expanded_files():
    declarations, definitions = [], []
    by_name = {m.NAME: m for m in FORMULATIONS}
    for name, rule in EXPANDED:
        module = by_name[name]
        U = ea.energy_in_e(module.terms(rule, EA, EI, eps0, kappa0))
        grad = [sp.diff(U, x) for x in ea.e]
        pairs = [(i, j) for i in range(8) for j in range(i, 8)]
        hess = [sp.diff(grad[i], ea.e[j]) for i, j in pairs]
        body = cpp.Body()
        body.comment("Inputs")
        free = U.free_symbols
        for param in PARAMS:
            if param in free:
                body.raw(f"const double {param} = in.{param};")
        for k, ek in enumerate(ea.e):
            body.raw(f"const double {ek} = e({k});")
        body.comment("Energy, gradient and Hessian in e, one CSE")
        reduced = cpp.cse_block(body, [U] + grad + hess)
        body.comment("Outputs")
        body.define("energy", reduced[0])
        for k in range(8):
            body.define(f"g{k}", reduced[1 + k])
            body.raw(f"(*gradient)({k}) = g{k};")
        for n, (i, j) in enumerate(pairs):
            body.define(f"h{i}{j}", reduced[9 + n])
        for i in range(8):
            for j in range(8):
                body.raw(f"(*hessian)({i}, {j}) = h{min(i, j)}{max(i, j)};")
        body.raw("return energy;")
        fname = f"{camel(name)}{camel(rule)}ExpandedEnergyGradientHessian"
        doc = (f"Benchmark reference, not used by the runtime: {module.TITLE}, rule {rule}.\n"
               "U, dU/de and d2U/de2 differentiated by SymPy from the energy written directly in\n"
               "e, with one CSE: the same values as the structured kernel, without its structure.\n"
               "Outputs must not be null.\n")
        decl, defn = cpp.function(signature(fname, "EnergyGradientHessian"), doc, body)
        declarations.append(decl + f"constexpr int k{fname[:-len('EnergyGradientHessian')]}Flops = "
                            f"{body.flops};\n")
        definitions.append(defn)
    source = "generate.py"
    header = (cpp.BANNER.format(source=source) + "#pragma once\n\n"
              '#include "kernel_types.h"\n\nnamespace ancf::generated {\n\n'
              + "\n".join(declarations) + "\n}  // namespace ancf::generated\n")
    cc = (cpp.BANNER.format(source=source) + '#include "expanded_reference.h"\n\n#include <cmath>\n\n'
          "namespace ancf::generated {\n\n" + "\n".join(definitions)
          + "\n}  // namespace ancf::generated\n")
    return {"expanded_reference.h": header, "expanded_reference.cc": cc}


def registry_file(entries):
    rows = []
    for module, rule, kinds, strains, n_residuals in entries:
        variants = [f"     {{{', '.join(f'&{name}' for name in names)},\n"
                    f"      {{{', '.join(str(n) for n in flops)}}}}},\n" for names, flops in kinds]
        rows.append(f'    {{"{module.NAME}", "{rule}", "{module.TITLE}",\n'
                    f'     {"true" if module.USES_REFERENCE_STRAIN else "false"}, {n_residuals},\n'
                    + "".join(variants) + f"     &{strains}}},")
    includes = "".join(f'#include "{m.NAME}.h"\n' for m in FORMULATIONS)
    return (cpp.BANNER.format(source="formulations/__init__.py") + '#include "kernel_registry.h"\n\n'
            + includes + "\nnamespace ancf::generated {\n\n"
            "const FormulationKernels kFormulationKernels[] = {\n" + "\n".join(rows) + "\n};\n"
            f"const int kNumFormulationKernels = {len(rows)};\n\n"
            "}  // namespace ancf::generated\n")


def batch_registry_file(entries, max_residuals):
    """generated/batch_registry.h: every batched kernel, type-erased, for a lane type."""
    rows = []
    for module, rule, kinds, _, n in entries:
        sizes = [1, 9, 73, n, 9 * n]
        refs = ["{" + ", ".join(f"&ErasedBatch<L, &{name}Batch<L>, {size}>"
                                for name, size in zip(names, sizes)) + "}" for names, _ in kinds]
        rows.append(f"      {{{refs[0]},\n       {refs[1]}}},  // {module.NAME}, {rule}")
    includes = "".join(f'#include "{m.NAME}_batch.h"\n' for m in FORMULATIONS)
    return (cpp.BANNER.format(source="formulations/__init__.py")
            + BATCH_REGISTRY_H.replace("INCLUDES", includes)
            .replace("NUM_INPUTS", str(len(PARAMS) + max_residuals))
            .replace("NUM_FORMULATIONS", str(len(entries))).replace("ROWS", "\n".join(rows)))


BATCH_REGISTRY_H = """#pragma once

// The batched kernels: the scalar kernels' statements on lanes of elements, one element per
// lane. Included only by the per-ISA translation units of src/element (batch_kernels.h),
// which supply the lane type L (L::V, double or a vector of doubles, and L::Sqrt); it must
// include nothing else with inline functions, since those are compiled for that ISA.

#include <cstring>

INCLUDES
namespace ancf::generated {

// Element constants per lane: l, EA, EI, eps0, kappa0, then the reference strains z0
// (KernelInput's fields, in its order).
constexpr int kBatchInputs = NUM_INPUTS;
constexpr int kNumBatchFormulations = NUM_FORMULATIONS;  // kNumFormulationKernels

// A batched kernel of W lanes on arrays of doubles, lane j of entry k at [k * W + j]: e has 8
// entries, in kBatchInputs, out those of its variant: U (1); U, dU/de (9); U, dU/de, d2U/de2
// column-major (73); r (n); r, dr/de row-major (9 n), n = num_strain_residuals.
using BatchKernel = void (*)(const double* e, const double* in, double* out);

template <typename L, void (*Kernel)(const typename L::V*, const typename L::V*, typename L::V*), int kOutputs>
void ErasedBatch(const double* e, const double* in, double* out) {
  typename L::V ev[8], iv[kBatchInputs], ov[kOutputs];
  std::memcpy(ev, e, sizeof ev);
  std::memcpy(iv, in, sizeof iv);
  Kernel(ev, iv, ov);
  std::memcpy(out, ov, sizeof ov);
}

// Every batched kernel for lanes L: [formulation and rule, as kFormulationKernels][curved][variant,
// as KernelVariants].
template <typename L>
struct BatchKernelTable {
  static constexpr BatchKernel kernels[kNumBatchFormulations][2][5] = {
ROWS
  };
};

}  // namespace ancf::generated
"""


KERNEL_TYPES_H = """#pragma once

#include <Eigen/Core>

namespace ancf::generated {

using Vector8 = Eigen::Matrix<double, 8, 1>;
using Matrix8 = Eigen::Matrix<double, 8, 8>;

// No formulation has more strain measures z (and strain residuals) than this.
constexpr int kMaxStrainResiduals = MAX_RESIDUALS;

// Element constants every elastic kernel reads (a formulation reads only those it uses).
struct KernelInput {
  double l = 0;       // reference length
  double EA = 0;      // axial stiffness
  double EI = 0;      // bending stiffness
  double eps0 = 0;    // reference axial strain (straight kernels, USES_REFERENCE_STRAIN)
  double kappa0 = 0;  // reference curvature, 1/length (idem)
  // A curved element's reference strains z0, which its Curved kernels measure from: the
  // Strains kernel at its reference nodal vector e0. Unread by the straight kernels.
  double reference_strains[kMaxStrainResiduals] = {};
};

}  // namespace ancf::generated
"""

KERNEL_REGISTRY_H = """#pragma once

#include "kernel_types.h"

namespace ancf::generated {

using EnergyKernel = double (*)(const Vector8& e, const KernelInput& in);
using EnergyGradientKernel = double (*)(const Vector8& e, const KernelInput& in, Vector8* gradient);
using EnergyGradientHessianKernel = double (*)(const Vector8& e, const KernelInput& in,
                                               Vector8* gradient, Matrix8* hessian);
using StrainResidualsKernel = void (*)(const Vector8& e, const KernelInput& in, double* residuals);
using StrainResidualsJacobianKernel = void (*)(const Vector8& e, const KernelInput& in,
                                               double* residuals, double* jacobian);
using StrainsKernel = void (*)(const Vector8& e, const KernelInput& in, double* strains);

// The five variants of one formulation and rule for one kind of reference.
struct KernelVariants {
  EnergyKernel energy;
  EnergyGradientKernel energy_gradient;
  EnergyGradientHessianKernel energy_gradient_hessian;
  StrainResidualsKernel strain_residuals;
  StrainResidualsJacobianKernel strain_residuals_jacobian;
  int flops[5];  // operation counts of the five, as emitted
};

// One elastic formulation with one quadrature rule, and its kernels.
struct FormulationKernels {
  const char* formulation;
  const char* rule;
  const char* title;
  bool uses_reference_strain;  // the straight kernels read KernelInput::eps0 and kappa0
  int num_strain_residuals;    // U = |r|^2 / 2 with r of this size; as many strains z
  KernelVariants straight;     // straight, unstrained reference (or eps0, kappa0)
  KernelVariants curved;       // any reference shape: strains measured from reference_strains
  StrainsKernel strains;       // z(e); reference_strains = strains(e0)
};

extern const FormulationKernels kFormulationKernels[];
extern const int kNumFormulationKernels;

}  // namespace ancf::generated
"""


def all_files():
    banner = cpp.BANNER.format(source="generate.py")
    files = load_files()
    entries = []
    for module in FORMULATIONS:
        f, e = formulation_files(module)
        files.update(f)
        entries += e
    max_residuals = max(entry[4] for entry in entries)
    files["kernel_types.h"] = banner + KERNEL_TYPES_H.replace("MAX_RESIDUALS", str(max_residuals))
    files["kernel_registry.h"] = banner + KERNEL_REGISTRY_H
    files["kernel_registry.cc"] = registry_file(entries)
    files["batch_registry.h"] = batch_registry_file(entries, max_residuals)
    files.update(expanded_files())
    return files


def check_sympy():
    if sp.__version__ == PINNED_SYMPY:
        return True
    print(f"SymPy {sp.__version__} found at {sp.__file__} ({sys.executable}); the committed "
          f"kernels come from SymPy {PINNED_SYMPY} (Debian 12 python3-sympy, /usr/bin/python3). "
          "Other versions print different code, so this one cannot regenerate or check them.",
          file=sys.stderr)
    return False


def write(folder, files):
    folder.mkdir(parents=True, exist_ok=True)
    for name, text in files.items():
        (folder / name).write_text(text)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=pathlib.Path, default=HERE.parent / "generated")
    parser.add_argument("--check", action="store_true",
                        help="regenerate into a temporary folder and diff against --out")
    parser.add_argument("--any-sympy", action="store_true",
                        help="generate even with a SymPy other than the pinned one")
    args = parser.parse_args()
    if not check_sympy() and not args.any_sympy:
        return SKIP if args.check else 2
    files = all_files()
    if not args.check:
        write(args.out, files)
        print(f"wrote {len(files)} files to {args.out}")
        return 0
    with tempfile.TemporaryDirectory() as tmp:
        write(pathlib.Path(tmp), files)
        stale = []
        for name, text in sorted(files.items()):
            committed = args.out / name
            old = committed.read_text() if committed.exists() else ""
            if old != text:
                stale.append(name)
                sys.stdout.writelines(difflib.unified_diff(
                    old.splitlines(True), text.splitlines(True),
                    f"committed/{name}", f"regenerated/{name}", n=2))
        extra = sorted(p.name for p in args.out.iterdir() if p.name not in files)
        if stale or extra:
            print(f"\ngenerated/ is stale: {', '.join(stale + extra)} differ from what codegen/ "
                  "emits. Run `/usr/bin/python3 codegen/generate.py` (any python3 with SymPy "
                  f"{PINNED_SYMPY}; `cmake --build build --target regenerate` finds one) "
                  "and commit the result.")
            return 1
    print(f"generated/ is fresh ({len(files)} files, SymPy {sp.__version__})")
    return 0


if __name__ == "__main__":
    if os.environ.get("PYTHONHASHSEED") != "0":  # set iteration order must not vary
        os.environ["PYTHONHASHSEED"] = "0"
        os.execv(sys.executable, [sys.executable] + sys.argv)
    sys.exit(main())

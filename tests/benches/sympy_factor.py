"""SymPy's factor on the half-angle image of a determinant, for the README's comparison.

    cargo run --release -p tests --example det_factors -- generated/models/puma560.dh --sympy \
        | grep '^sympy:' | cut -c8- | python3 tests/benches/sympy_factor.py

Each c_q, s_q becomes (1 - t^2)/(1 + t^2), 2t/(1 + t^2), the result is scaled by
(1 + t^2)^d for each angle's degree d, as `codegen::cas::factor_trig` does, and factored.
"""
import re
import sys
import timeit

import sympy

text = sys.stdin.read().strip()
angles = sorted(set(re.findall(r"\b[cs]_(\w+)", text)))
names = sorted(set(re.findall(r"\b[A-Za-z_]\w*\b", text)))
symbols = {n: sympy.Symbol(n) for n in names}
p = sympy.sympify(text, locals=symbols)
image = p
for q in angles:
    t = sympy.Symbol("t_" + q)
    c, s = symbols.get("c_" + q), symbols.get("s_" + q)
    d = sympy.Poly(p, *[x for x in (c, s) if x is not None]).total_degree()
    subs = {}
    if c is not None:
        subs[c] = (1 - t**2) / (1 + t**2)
    if s is not None:
        subs[s] = 2 * t / (1 + t**2)
    image = sympy.cancel(image.subs(subs) * (1 + t**2) ** d)
image = sympy.expand(image)
runs = 5
seconds = min(timeit.repeat(lambda: sympy.factor(image), number=1, repeat=runs))
print(f"sympy {sympy.__version__}: factor of a {len(image.as_ordered_terms())}-term image "
      f"in {seconds * 1e3:.2f} ms (best of {runs})")
print(sympy.factor(image))

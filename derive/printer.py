"""C printer for kernel bodies: symbols to array slots, small powers as products.

The printed text is plain C arithmetic, which Cython compiles unchanged inside `nogil`
functions (no `pow`, no ternaries, no casts).
"""
from sympy.printing.c import C99CodePrinter

# Names that must not be used for temporaries (C and Cython keywords the kernels may meet).
RESERVED = frozenset(
    "auto break case char const continue default do double else enum extern float for goto if "
    "inline int long register restrict return short signed sizeof static struct switch typedef "
    "union unsigned void volatile while cdef cpdef def in is not and or lambda pass print "
    "with nogil gil include cimport import from as".split())


def safe_name(name):
    """Mangle a symbol name away from keywords and characters C does not allow."""
    clean = "".join(c if c.isalnum() or c == "_" else "_" for c in name)
    if not clean or clean[0].isdigit() or clean in RESERVED:
        clean = "s_" + clean
    return clean


class KernelPrinter(C99CodePrinter):
    """Prints SymPy expressions as C with symbols mapped to array slots."""

    def __init__(self, slots=None):
        super().__init__()
        self.slots = dict(slots or {})

    def _print_Symbol(self, expr):
        return self.slots.get(expr, safe_name(expr.name))

    def _print_Rational(self, expr):
        return f"({expr.p}.0/{expr.q}.0)"

    def _print_Integer(self, expr):
        return f"{int(expr)}.0"

    def _product(self, base, n):
        b = self.parenthesize(base, 100)  # atom-tight: parenthesise anything compound
        # The product is wrapped whole so that it can stand as a denominator.
        return b if n == 1 else "(" + "*".join([b] * n) + ")"

    def _print_Pow(self, expr):
        base, ex = expr.as_base_exp()
        if ex.is_Integer:
            n = int(ex)
            if n > 0:
                return self._product(base, n)
            if n < 0:
                return f"1.0/({self._product(base, -n)})"
        if ex.is_Rational and ex.q == 2:
            whole, sign = abs(ex.p) // 2, 1 if ex.p > 0 else -1
            root = f"sqrt({self._print(base)})"
            body = root if whole == 0 else f"({self._product(base, whole)}*{root})"
            return body if sign > 0 else f"1.0/({body})"
        raise ValueError(f"kernel printer: unsupported power {expr}")


def flop_count(expr):
    """Floating-point operations of an expression as the printer emits it.

    Add and Mul with n arguments cost n-1, a negation or reciprocal 1, an integer power
    |n|-1 multiplications (+1 division when negative), a half-integer power x^(k+1/2) its
    x^k, one sqrt and one product more.
    """
    if expr.is_Atom:
        return 0
    own = 0
    args = expr.args
    if expr.is_Add or expr.is_Mul:
        own = len(args) - 1
        if expr.is_Mul and args[0] == -1:
            own = len(args) - 1  # -1*x prints as -x: one negation instead of a product
    elif expr.is_Pow:
        base, ex = args
        if ex.is_Integer:
            own = abs(int(ex)) - 1 + (1 if ex < 0 else 0)
        elif ex.is_Rational and ex.q == 2:
            whole = abs(ex.p) // 2              # x^whole (whole-1 products) times sqrt(x)
            own = (whole + 1 if whole else 1) + (1 if ex < 0 else 0)
        args = (base,)
    else:
        own = 1
    return own + sum(flop_count(a) for a in args)

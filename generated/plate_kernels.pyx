# cython: language_level=3, boundscheck=False, wraparound=False, cdivision=True, initializedcheck=False
# generated — do not edit. Change derive/ or templates/ and run `ancf generate`.
# template: plate_kernels.pyx.jinja
# inputs: sha256 e39d04f88e821e943c640bc5b358edfb6df67c4396ed4db0933938aae6aab700
# operations: energy_density=95, energy_gradient=431, energy_hessian=2259, strain_curvature=64, hermite=53, rigidities=15, mass16=70, load16=13

"""ANCF thin-plate kernels (Yoo et al. 2004).

Pointwise functions are emitted from the SymPy derivation; the element loop gathers the
local vectors q = B e at the Gauss points by sum factorisation over the Kronecker
structure S_ij = s_i(p1) s_j(p2), evaluates the energy density there, and scatters
Bᵀ ∂W (and Bᵀ ∂²W B) back. Calling convention: inputs, then caller-allocated outputs.
The functions are exported as capsules named by their C signatures; ancf.kernels wraps them
for Python with shape checks.
"""
from cpython.pycapsule cimport PyCapsule_New

from libc.math cimport sqrt
from libc.string cimport memset

cdef extern from *:
    # Pointers that no other pointer of the same call overlaps (the pointwise kernels' lanes).
    ctypedef double* double_restrict "double * __restrict__"
    ctypedef const double* const_double_restrict "const double * __restrict__"

CURVATURE_NORMALIZATION = "cubed"
OPERATIONS = { "energy_density": 95, "energy_gradient": 431, "energy_hessian": 2259, "strain_curvature": 64, "hermite": 53, "rigidities": 15, "mass16": 70, "load16": 13 }
# Derivative orders (p1, p2) of the local vectors r_,1 r_,2 r_,11 r_,12 r_,22.
ORDERS = ((1, 0), (0, 1), (2, 0), (1, 1), (0, 2), )
# Element shape index k -> (corner along p1, corner along p2, nodal type in [r, r_,1, r_,2, r_,12]).
NODE_MAP = ((0, 0, 0), (0, 0, 2), (0, 1, 0), (0, 1, 2), (0, 0, 1), (0, 0, 3), (0, 1, 1), (0, 1, 3), (1, 0, 0), (1, 0, 2), (1, 1, 0), (1, 1, 2), (1, 0, 1), (1, 0, 3), (1, 1, 1), (1, 1, 3), )
MAX_GAUSS = 10
N_PARAMS = 5   # P = (D11, D22, D12, D1122, h)
cdef inline void _energy_density(const double* q, const double* P, double* W) noexcept nogil:
    # W(q; P); 95 operations after CSE
    cdef double t0 = ((1.0/2.0))*(q[0]*q[0]) + ((1.0/2.0))*(q[1]*q[1]) + ((1.0/2.0))*(q[2]*q[2]) + (-1.0/2.0)
    cdef double t1 = ((1.0/2.0))*(q[3]*q[3]) + ((1.0/2.0))*(q[4]*q[4]) + ((1.0/2.0))*(q[5]*q[5]) + (-1.0/2.0)
    cdef double t2 = q[0]*q[4] - q[1]*q[3]
    cdef double t3 = q[1]*q[5] - q[2]*q[4]
    cdef double t4 = -q[0]*q[5] + q[2]*q[3]
    cdef double t5 = 1.0/((((t2*t2) + (t3*t3) + (t4*t4))*((t2*t2) + (t3*t3) + (t4*t4))*((t2*t2) + (t3*t3) + (t4*t4))))
    cdef double t6 = q[6]*t3 + q[7]*t4 + q[8]*t2
    cdef double t7 = ((1.0/2.0))*t5
    cdef double t8 = q[12]*t3 + q[13]*t4 + q[14]*t2
    W[0] = P[0]*(t6*t6)*t7 + P[3]*t5*t6*t8 + P[2]*t5*((q[10]*t4 + q[11]*t2 + q[9]*t3)*(q[10]*t4 + q[11]*t2 + q[9]*t3)) + P[1]*t7*(t8*t8) + 6.0*(P[0]*(t0*t0) + 2.0*P[3]*t0*t1 + 2.0*P[2]*((((1.0/2.0))*q[0]*q[3] + ((1.0/2.0))*q[1]*q[4] + ((1.0/2.0))*q[2]*q[5])*(((1.0/2.0))*q[0]*q[3] + ((1.0/2.0))*q[1]*q[4] + ((1.0/2.0))*q[2]*q[5])) + P[1]*(t1*t1))/(P[4]*P[4])

cdef inline void _energy_density_lanes(const_double_restrict q, const_double_restrict P, double_restrict W) noexcept nogil:
    # W(q; P) at 4 points, [slot][point]; 95 operations a point
    cdef double t0
    cdef double t1
    cdef double t2
    cdef double t3
    cdef double t4
    cdef double t5
    cdef double t6
    cdef double t7
    cdef double t8
    cdef int lane
    for lane in range(4):
        t0 = ((1.0/2.0))*(q[0 + lane]*q[0 + lane]) + ((1.0/2.0))*(q[100 + lane]*q[100 + lane]) + ((1.0/2.0))*(q[200 + lane]*q[200 + lane]) + (-1.0/2.0)
        t1 = ((1.0/2.0))*(q[300 + lane]*q[300 + lane]) + ((1.0/2.0))*(q[400 + lane]*q[400 + lane]) + ((1.0/2.0))*(q[500 + lane]*q[500 + lane]) + (-1.0/2.0)
        t2 = q[0 + lane]*q[400 + lane] - q[100 + lane]*q[300 + lane]
        t3 = q[100 + lane]*q[500 + lane] - q[200 + lane]*q[400 + lane]
        t4 = -q[0 + lane]*q[500 + lane] + q[200 + lane]*q[300 + lane]
        t5 = 1.0/((((t2*t2) + (t3*t3) + (t4*t4))*((t2*t2) + (t3*t3) + (t4*t4))*((t2*t2) + (t3*t3) + (t4*t4))))
        t6 = q[600 + lane]*t3 + q[700 + lane]*t4 + q[800 + lane]*t2
        t7 = ((1.0/2.0))*t5
        t8 = q[1200 + lane]*t3 + q[1300 + lane]*t4 + q[1400 + lane]*t2
        W[lane] = P[0]*(t6*t6)*t7 + P[3]*t5*t6*t8 + P[2]*t5*((q[1000 + lane]*t4 + q[1100 + lane]*t2 + q[900 + lane]*t3)*(q[1000 + lane]*t4 + q[1100 + lane]*t2 + q[900 + lane]*t3)) + P[1]*t7*(t8*t8) + 6.0*(P[0]*(t0*t0) + 2.0*P[3]*t0*t1 + 2.0*P[2]*((((1.0/2.0))*q[0 + lane]*q[300 + lane] + ((1.0/2.0))*q[100 + lane]*q[400 + lane] + ((1.0/2.0))*q[200 + lane]*q[500 + lane])*(((1.0/2.0))*q[0 + lane]*q[300 + lane] + ((1.0/2.0))*q[100 + lane]*q[400 + lane] + ((1.0/2.0))*q[200 + lane]*q[500 + lane])) + P[1]*(t1*t1))/(P[4]*P[4])

cdef inline void _energy_gradient(const double* q, const double* P, double* g) noexcept nogil:
    # ∂W/∂q (15); 431 operations after CSE
    cdef double t0 = 2.0*q[0]
    cdef double t1 = ((1.0/2.0))*(q[0]*q[0]) + ((1.0/2.0))*(q[1]*q[1]) + ((1.0/2.0))*(q[2]*q[2]) + (-1.0/2.0)
    cdef double t2 = P[0]*t1
    cdef double t3 = ((1.0/2.0))*(q[3]*q[3]) + ((1.0/2.0))*(q[4]*q[4]) + ((1.0/2.0))*(q[5]*q[5]) + (-1.0/2.0)
    cdef double t4 = P[3]*t3
    cdef double t5 = P[2]*(((1.0/2.0))*q[0]*q[3] + ((1.0/2.0))*q[1]*q[4] + ((1.0/2.0))*q[2]*q[5])
    cdef double t6 = 2.0*q[3]
    cdef double t7 = 6.0/(P[4]*P[4])
    cdef double t8 = q[13]*q[5]
    cdef double t9 = q[1]*q[5]
    cdef double t10 = q[2]*q[4]
    cdef double t11 = -t10 + t9
    cdef double t12 = q[0]*q[5]
    cdef double t13 = q[2]*q[3] - t12
    cdef double t14 = q[0]*q[4]
    cdef double t15 = q[1]*q[3]
    cdef double t16 = t14 - t15
    cdef double t17 = q[6]*t11 + q[7]*t13 + q[8]*t16
    cdef double t18 = (t11*t11) + (t13*t13) + (t16*t16)
    cdef double t19 = 1.0/((t18*t18*t18))
    cdef double t20 = P[3]*t19
    cdef double t21 = t17*t20
    cdef double t22 = q[4]*q[8]
    cdef double t23 = q[5]*q[7]
    cdef double t24 = q[12]*t11 + q[13]*t13 + q[14]*t16
    cdef double t25 = t20*t24
    cdef double t26 = 1.0/((t18*t18*t18*t18))
    cdef double t27 = 6.0*t16
    cdef double t28 = t26*(-q[4]*t27 + 6.0*q[5]*t13)
    cdef double t29 = q[10]*t13 + q[11]*t16 + q[9]*t11
    cdef double t30 = P[2]*(t29*t29)
    cdef double t31 = 2.0*q[5]
    cdef double t32 = P[2]*t19*t29
    cdef double t33 = ((1.0/2.0))*P[0]
    cdef double t34 = (t17*t17)*t33
    cdef double t35 = t17*t19*t33
    cdef double t36 = ((1.0/2.0))*P[1]
    cdef double t37 = (t24*t24)*t36
    cdef double t38 = t19*t24*t36
    cdef double t39 = P[3]*t17*t24
    cdef double t40 = 2.0*q[1]
    cdef double t41 = 2.0*q[4]
    cdef double t42 = q[12]*q[5]
    cdef double t43 = q[14]*q[3]
    cdef double t44 = q[3]*q[8]
    cdef double t45 = q[3]*t27 - 6.0*q[5]*t11
    cdef double t46 = t26*t30
    cdef double t47 = 2.0*q[11]
    cdef double t48 = t26*t45
    cdef double t49 = 2.0*q[2]
    cdef double t50 = q[12]*q[4]
    cdef double t51 = q[3]*q[7]
    cdef double t52 = q[4]*q[6]
    cdef double t53 = 6.0*t13
    cdef double t54 = -q[3]*t53 + 6.0*q[4]*t11
    cdef double t55 = 2.0*q[9]
    cdef double t56 = 2.0*q[10]
    cdef double t57 = t26*t54
    cdef double t58 = P[3]*t1
    cdef double t59 = P[1]*t3
    cdef double t60 = q[1]*q[14]
    cdef double t61 = q[1]*q[8]
    cdef double t62 = q[1]*t27 - q[2]*t53
    cdef double t63 = t26*t62
    cdef double t64 = q[0]*q[14]
    cdef double t65 = q[12]*q[2]
    cdef double t66 = q[0]*q[8]
    cdef double t67 = q[2]*q[6]
    cdef double t68 = -q[0]*t27 + 6.0*q[2]*t11
    cdef double t69 = t26*t68
    cdef double t70 = q[0]*q[13]
    cdef double t71 = q[0]*q[7]
    cdef double t72 = q[0]*t53 - 6.0*q[1]*t11
    cdef double t73 = t26*t72
    cdef double t74 = -2.0*t10 + 2.0*t9
    cdef double t75 = 2.0*q[2]*q[3] - 2.0*t12
    cdef double t76 = 2.0*t14 - 2.0*t15
    g[0] = t21*(q[14]*q[4] - t8) + t25*(t22 - t23) + t28*t30 + t28*t34 + t28*t37 + t28*t39 + t32*(-q[10]*t31 + 2.0*q[11]*q[4]) + t35*(2.0*t22 - 2.0*t23) + t38*(2.0*q[14]*q[4] - 2.0*t8) + t7*(t0*t2 + t0*t4 + t5*t6)
    g[1] = t21*(t42 - t43) + t25*(q[5]*q[6] - t44) + t32*(-q[3]*t47 + 2.0*q[5]*q[9]) + t34*t48 + t35*(2.0*q[5]*q[6] - 2.0*t44) + t37*t48 + t38*(2.0*t42 - 2.0*t43) + t39*t48 + t45*t46 + t7*(t2*t40 + t4*t40 + t41*t5)
    g[2] = t21*(q[13]*q[3] - t50) + t25*(t51 - t52) + t32*(q[3]*t56 - q[4]*t55) + t34*t57 + t35*(2.0*t51 - 2.0*t52) + t37*t57 + t38*(2.0*q[13]*q[3] - 2.0*t50) + t39*t57 + t46*t54 + t7*(t2*t49 + t31*t5 + t4*t49)
    g[3] = t21*(q[13]*q[2] - t60) + t25*(q[2]*q[7] - t61) + t32*(-q[1]*t47 + 2.0*q[10]*q[2]) + t34*t63 + t35*(2.0*q[2]*q[7] - 2.0*t61) + t37*t63 + t38*(2.0*q[13]*q[2] - 2.0*t60) + t39*t63 + t46*t62 + t7*(t0*t5 + t58*t6 + t59*t6)
    g[4] = t21*(t64 - t65) + t25*(t66 - t67) + t32*(q[0]*t47 - q[2]*t55) + t34*t69 + t35*(2.0*t66 - 2.0*t67) + t37*t69 + t38*(2.0*t64 - 2.0*t65) + t39*t69 + t46*t68 + t7*(t40*t5 + t41*t58 + t41*t59)
    g[5] = t21*(q[1]*q[12] - t70) + t25*(q[1]*q[6] - t71) + t32*(-q[0]*t56 + 2.0*q[1]*q[9]) + t34*t73 + t35*(2.0*q[1]*q[6] - 2.0*t71) + t37*t73 + t38*(2.0*q[1]*q[12] - 2.0*t70) + t39*t73 + t46*t72 + t7*(t31*t58 + t31*t59 + t49*t5)
    g[6] = t11*t25 + t35*t74
    g[7] = t13*t25 + t35*t75
    g[8] = t16*t25 + t35*t76
    g[9] = t32*t74
    g[10] = t32*t75
    g[11] = t32*t76
    g[12] = t11*t21 + t38*t74
    g[13] = t13*t21 + t38*t75
    g[14] = t16*t21 + t38*t76

cdef inline void _energy_gradient_lanes(const_double_restrict q, const_double_restrict P, double_restrict g) noexcept nogil:
    # ∂W/∂q (15) at 4 points, [slot][point]; 431 operations a point
    cdef double t0
    cdef double t1
    cdef double t2
    cdef double t3
    cdef double t4
    cdef double t5
    cdef double t6
    cdef double t7
    cdef double t8
    cdef double t9
    cdef double t10
    cdef double t11
    cdef double t12
    cdef double t13
    cdef double t14
    cdef double t15
    cdef double t16
    cdef double t17
    cdef double t18
    cdef double t19
    cdef double t20
    cdef double t21
    cdef double t22
    cdef double t23
    cdef double t24
    cdef double t25
    cdef double t26
    cdef double t27
    cdef double t28
    cdef double t29
    cdef double t30
    cdef double t31
    cdef double t32
    cdef double t33
    cdef double t34
    cdef double t35
    cdef double t36
    cdef double t37
    cdef double t38
    cdef double t39
    cdef double t40
    cdef double t41
    cdef double t42
    cdef double t43
    cdef double t44
    cdef double t45
    cdef double t46
    cdef double t47
    cdef double t48
    cdef double t49
    cdef double t50
    cdef double t51
    cdef double t52
    cdef double t53
    cdef double t54
    cdef double t55
    cdef double t56
    cdef double t57
    cdef double t58
    cdef double t59
    cdef double t60
    cdef double t61
    cdef double t62
    cdef double t63
    cdef double t64
    cdef double t65
    cdef double t66
    cdef double t67
    cdef double t68
    cdef double t69
    cdef double t70
    cdef double t71
    cdef double t72
    cdef double t73
    cdef double t74
    cdef double t75
    cdef double t76
    cdef int lane
    for lane in range(4):
        t0 = 2.0*q[0 + lane]
        t1 = ((1.0/2.0))*(q[0 + lane]*q[0 + lane]) + ((1.0/2.0))*(q[100 + lane]*q[100 + lane]) + ((1.0/2.0))*(q[200 + lane]*q[200 + lane]) + (-1.0/2.0)
        t2 = P[0]*t1
        t3 = ((1.0/2.0))*(q[300 + lane]*q[300 + lane]) + ((1.0/2.0))*(q[400 + lane]*q[400 + lane]) + ((1.0/2.0))*(q[500 + lane]*q[500 + lane]) + (-1.0/2.0)
        t4 = P[3]*t3
        t5 = P[2]*(((1.0/2.0))*q[0 + lane]*q[300 + lane] + ((1.0/2.0))*q[100 + lane]*q[400 + lane] + ((1.0/2.0))*q[200 + lane]*q[500 + lane])
        t6 = 2.0*q[300 + lane]
        t7 = 6.0/(P[4]*P[4])
        t8 = q[1300 + lane]*q[500 + lane]
        t9 = q[100 + lane]*q[500 + lane]
        t10 = q[200 + lane]*q[400 + lane]
        t11 = -t10 + t9
        t12 = q[0 + lane]*q[500 + lane]
        t13 = q[200 + lane]*q[300 + lane] - t12
        t14 = q[0 + lane]*q[400 + lane]
        t15 = q[100 + lane]*q[300 + lane]
        t16 = t14 - t15
        t17 = q[600 + lane]*t11 + q[700 + lane]*t13 + q[800 + lane]*t16
        t18 = (t11*t11) + (t13*t13) + (t16*t16)
        t19 = 1.0/((t18*t18*t18))
        t20 = P[3]*t19
        t21 = t17*t20
        t22 = q[400 + lane]*q[800 + lane]
        t23 = q[500 + lane]*q[700 + lane]
        t24 = q[1200 + lane]*t11 + q[1300 + lane]*t13 + q[1400 + lane]*t16
        t25 = t20*t24
        t26 = 1.0/((t18*t18*t18*t18))
        t27 = 6.0*t16
        t28 = t26*(-q[400 + lane]*t27 + 6.0*q[500 + lane]*t13)
        t29 = q[1000 + lane]*t13 + q[1100 + lane]*t16 + q[900 + lane]*t11
        t30 = P[2]*(t29*t29)
        t31 = 2.0*q[500 + lane]
        t32 = P[2]*t19*t29
        t33 = ((1.0/2.0))*P[0]
        t34 = (t17*t17)*t33
        t35 = t17*t19*t33
        t36 = ((1.0/2.0))*P[1]
        t37 = (t24*t24)*t36
        t38 = t19*t24*t36
        t39 = P[3]*t17*t24
        t40 = 2.0*q[100 + lane]
        t41 = 2.0*q[400 + lane]
        t42 = q[1200 + lane]*q[500 + lane]
        t43 = q[1400 + lane]*q[300 + lane]
        t44 = q[300 + lane]*q[800 + lane]
        t45 = q[300 + lane]*t27 - 6.0*q[500 + lane]*t11
        t46 = t26*t30
        t47 = 2.0*q[1100 + lane]
        t48 = t26*t45
        t49 = 2.0*q[200 + lane]
        t50 = q[1200 + lane]*q[400 + lane]
        t51 = q[300 + lane]*q[700 + lane]
        t52 = q[400 + lane]*q[600 + lane]
        t53 = 6.0*t13
        t54 = -q[300 + lane]*t53 + 6.0*q[400 + lane]*t11
        t55 = 2.0*q[900 + lane]
        t56 = 2.0*q[1000 + lane]
        t57 = t26*t54
        t58 = P[3]*t1
        t59 = P[1]*t3
        t60 = q[100 + lane]*q[1400 + lane]
        t61 = q[100 + lane]*q[800 + lane]
        t62 = q[100 + lane]*t27 - q[200 + lane]*t53
        t63 = t26*t62
        t64 = q[0 + lane]*q[1400 + lane]
        t65 = q[1200 + lane]*q[200 + lane]
        t66 = q[0 + lane]*q[800 + lane]
        t67 = q[200 + lane]*q[600 + lane]
        t68 = -q[0 + lane]*t27 + 6.0*q[200 + lane]*t11
        t69 = t26*t68
        t70 = q[0 + lane]*q[1300 + lane]
        t71 = q[0 + lane]*q[700 + lane]
        t72 = q[0 + lane]*t53 - 6.0*q[100 + lane]*t11
        t73 = t26*t72
        t74 = -2.0*t10 + 2.0*t9
        t75 = 2.0*q[200 + lane]*q[300 + lane] - 2.0*t12
        t76 = 2.0*t14 - 2.0*t15
        g[0 + lane] = t21*(q[1400 + lane]*q[400 + lane] - t8) + t25*(t22 - t23) + t28*t30 + t28*t34 + t28*t37 + t28*t39 + t32*(-q[1000 + lane]*t31 + 2.0*q[1100 + lane]*q[400 + lane]) + t35*(2.0*t22 - 2.0*t23) + t38*(2.0*q[1400 + lane]*q[400 + lane] - 2.0*t8) + t7*(t0*t2 + t0*t4 + t5*t6)
        g[100 + lane] = t21*(t42 - t43) + t25*(q[500 + lane]*q[600 + lane] - t44) + t32*(-q[300 + lane]*t47 + 2.0*q[500 + lane]*q[900 + lane]) + t34*t48 + t35*(2.0*q[500 + lane]*q[600 + lane] - 2.0*t44) + t37*t48 + t38*(2.0*t42 - 2.0*t43) + t39*t48 + t45*t46 + t7*(t2*t40 + t4*t40 + t41*t5)
        g[200 + lane] = t21*(q[1300 + lane]*q[300 + lane] - t50) + t25*(t51 - t52) + t32*(q[300 + lane]*t56 - q[400 + lane]*t55) + t34*t57 + t35*(2.0*t51 - 2.0*t52) + t37*t57 + t38*(2.0*q[1300 + lane]*q[300 + lane] - 2.0*t50) + t39*t57 + t46*t54 + t7*(t2*t49 + t31*t5 + t4*t49)
        g[300 + lane] = t21*(q[1300 + lane]*q[200 + lane] - t60) + t25*(q[200 + lane]*q[700 + lane] - t61) + t32*(-q[100 + lane]*t47 + 2.0*q[1000 + lane]*q[200 + lane]) + t34*t63 + t35*(2.0*q[200 + lane]*q[700 + lane] - 2.0*t61) + t37*t63 + t38*(2.0*q[1300 + lane]*q[200 + lane] - 2.0*t60) + t39*t63 + t46*t62 + t7*(t0*t5 + t58*t6 + t59*t6)
        g[400 + lane] = t21*(t64 - t65) + t25*(t66 - t67) + t32*(q[0 + lane]*t47 - q[200 + lane]*t55) + t34*t69 + t35*(2.0*t66 - 2.0*t67) + t37*t69 + t38*(2.0*t64 - 2.0*t65) + t39*t69 + t46*t68 + t7*(t40*t5 + t41*t58 + t41*t59)
        g[500 + lane] = t21*(q[100 + lane]*q[1200 + lane] - t70) + t25*(q[100 + lane]*q[600 + lane] - t71) + t32*(-q[0 + lane]*t56 + 2.0*q[100 + lane]*q[900 + lane]) + t34*t73 + t35*(2.0*q[100 + lane]*q[600 + lane] - 2.0*t71) + t37*t73 + t38*(2.0*q[100 + lane]*q[1200 + lane] - 2.0*t70) + t39*t73 + t46*t72 + t7*(t31*t58 + t31*t59 + t49*t5)
        g[600 + lane] = t11*t25 + t35*t74
        g[700 + lane] = t13*t25 + t35*t75
        g[800 + lane] = t16*t25 + t35*t76
        g[900 + lane] = t32*t74
        g[1000 + lane] = t32*t75
        g[1100 + lane] = t32*t76
        g[1200 + lane] = t11*t21 + t38*t74
        g[1300 + lane] = t13*t21 + t38*t75
        g[1400 + lane] = t16*t21 + t38*t76

cdef inline void _energy_hessian(const double* q, const double* P, double* g, double* H) noexcept nogil:
    # ∂W/∂q (15) and ∂²W/∂q² (15×15, row-major, symmetric); 2259 operations after CSE
    cdef double t0 = (q[0]*q[0])
    cdef double t1 = (q[1]*q[1])
    cdef double t2 = (q[2]*q[2])
    cdef double t3 = ((1.0/2.0))*t0 + ((1.0/2.0))*t1 + ((1.0/2.0))*t2 + (-1.0/2.0)
    cdef double t4 = 2.0*P[0]
    cdef double t5 = t3*t4
    cdef double t6 = (q[3]*q[3])
    cdef double t7 = (q[4]*q[4])
    cdef double t8 = (q[5]*q[5])
    cdef double t9 = ((1.0/2.0))*t6 + ((1.0/2.0))*t7 + ((1.0/2.0))*t8 + (-1.0/2.0)
    cdef double t10 = 2.0*P[3]
    cdef double t11 = t10*t9
    cdef double t12 = P[2]*q[3]
    cdef double t13 = q[0]*q[3]
    cdef double t14 = q[1]*q[4]
    cdef double t15 = q[2]*q[5]
    cdef double t16 = t13 + t14 + t15
    cdef double t17 = 6.0/(P[4]*P[4])
    cdef double t18 = q[13]*q[5]
    cdef double t19 = q[14]*q[4] - t18
    cdef double t20 = q[1]*q[5]
    cdef double t21 = q[2]*q[4]
    cdef double t22 = t20 - t21
    cdef double t23 = q[0]*q[5]
    cdef double t24 = q[2]*q[3] - t23
    cdef double t25 = q[0]*q[4]
    cdef double t26 = q[1]*q[3]
    cdef double t27 = t25 - t26
    cdef double t28 = q[6]*t22 + q[7]*t24 + q[8]*t27
    cdef double t29 = (t27*t27)
    cdef double t30 = (t22*t22)
    cdef double t31 = (t24*t24)
    cdef double t32 = t29 + t30 + t31
    cdef double t33 = 1.0/((t32*t32*t32))
    cdef double t34 = P[3]*t33
    cdef double t35 = t28*t34
    cdef double t36 = q[4]*q[8]
    cdef double t37 = q[5]*q[7]
    cdef double t38 = t36 - t37
    cdef double t39 = q[12]*t22 + q[13]*t24 + q[14]*t27
    cdef double t40 = t34*t39
    cdef double t41 = 1.0/((t32*t32*t32*t32))
    cdef double t42 = 6.0*t27
    cdef double t43 = -q[4]*t42 + 6.0*q[5]*t24
    cdef double t44 = t41*t43
    cdef double t45 = q[10]*t24 + q[11]*t27 + q[9]*t22
    cdef double t46 = (t45*t45)
    cdef double t47 = P[2]*t46
    cdef double t48 = q[10]*q[5]
    cdef double t49 = 2.0*q[11]*q[4] - 2.0*t48
    cdef double t50 = P[2]*t33
    cdef double t51 = t45*t50
    cdef double t52 = ((1.0/2.0))*t44
    cdef double t53 = P[0]*(t28*t28)
    cdef double t54 = 2.0*t36 - 2.0*t37
    cdef double t55 = P[0]*t33
    cdef double t56 = t28*t55
    cdef double t57 = ((1.0/2.0))*t56
    cdef double t58 = P[1]*(t39*t39)
    cdef double t59 = 2.0*q[14]*q[4] - 2.0*t18
    cdef double t60 = P[1]*t33
    cdef double t61 = t39*t60
    cdef double t62 = ((1.0/2.0))*t61
    cdef double t63 = t28*t44
    cdef double t64 = P[3]*t39
    cdef double t65 = P[2]*t16
    cdef double t66 = q[12]*q[5]
    cdef double t67 = q[14]*q[3]
    cdef double t68 = t66 - t67
    cdef double t69 = q[3]*q[8]
    cdef double t70 = q[5]*q[6] - t69
    cdef double t71 = 6.0*q[5]
    cdef double t72 = q[3]*t42 - t22*t71
    cdef double t73 = t41*t47
    cdef double t74 = q[11]*q[3]
    cdef double t75 = 2.0*q[5]*q[9] - 2.0*t74
    cdef double t76 = t41*t72
    cdef double t77 = ((1.0/2.0))*t53
    cdef double t78 = 2.0*q[5]*q[6] - 2.0*t69
    cdef double t79 = ((1.0/2.0))*t58
    cdef double t80 = 2.0*t66 - 2.0*t67
    cdef double t81 = t28*t64
    cdef double t82 = q[12]*q[4]
    cdef double t83 = q[13]*q[3] - t82
    cdef double t84 = q[3]*q[7]
    cdef double t85 = q[4]*q[6]
    cdef double t86 = t84 - t85
    cdef double t87 = 6.0*t24
    cdef double t88 = -q[3]*t87 + 6.0*q[4]*t22
    cdef double t89 = q[4]*q[9]
    cdef double t90 = q[10]*q[3]
    cdef double t91 = -2.0*t89 + 2.0*t90
    cdef double t92 = t41*t88
    cdef double t93 = 2.0*t84 - 2.0*t85
    cdef double t94 = 2.0*q[13]*q[3] - 2.0*t82
    cdef double t95 = t10*t3
    cdef double t96 = 2.0*P[1]
    cdef double t97 = t9*t96
    cdef double t98 = q[1]*q[14]
    cdef double t99 = q[13]*q[2] - t98
    cdef double t100 = q[1]*q[8]
    cdef double t101 = q[2]*q[7] - t100
    cdef double t102 = q[1]*t42 - q[2]*t87
    cdef double t103 = q[1]*q[11]
    cdef double t104 = 2.0*q[10]*q[2] - 2.0*t103
    cdef double t105 = t102*t41
    cdef double t106 = 2.0*q[2]*q[7] - 2.0*t100
    cdef double t107 = 2.0*q[13]*q[2] - 2.0*t98
    cdef double t108 = q[0]*q[14]
    cdef double t109 = q[12]*q[2]
    cdef double t110 = t108 - t109
    cdef double t111 = q[0]*q[8]
    cdef double t112 = q[2]*q[6]
    cdef double t113 = t111 - t112
    cdef double t114 = -q[0]*t42 + 6.0*q[2]*t22
    cdef double t115 = q[2]*q[9]
    cdef double t116 = q[0]*q[11]
    cdef double t117 = -2.0*t115 + 2.0*t116
    cdef double t118 = t114*t41
    cdef double t119 = 2.0*t111 - 2.0*t112
    cdef double t120 = 2.0*t108 - 2.0*t109
    cdef double t121 = q[0]*q[13]
    cdef double t122 = q[1]*q[12] - t121
    cdef double t123 = q[0]*q[7]
    cdef double t124 = q[1]*q[6] - t123
    cdef double t125 = q[0]*t87 - 6.0*q[1]*t22
    cdef double t126 = q[0]*q[10]
    cdef double t127 = 2.0*q[1]*q[9] - 2.0*t126
    cdef double t128 = t125*t41
    cdef double t129 = 2.0*q[1]*q[6] - 2.0*t123
    cdef double t130 = 2.0*q[1]*q[12] - 2.0*t121
    cdef double t131 = 2.0*t21
    cdef double t132 = 2.0*t20
    cdef double t133 = -t131 + t132
    cdef double t134 = 2.0*t23
    cdef double t135 = 2.0*q[2]*q[3] - t134
    cdef double t136 = 2.0*t26
    cdef double t137 = 2.0*t25
    cdef double t138 = -t136 + t137
    cdef double t139 = t11 + t5
    cdef double t140 = 6.0*t7
    cdef double t141 = 6.0*t8
    cdef double t142 = -t140 - t141
    cdef double t143 = t49*t50
    cdef double t144 = t142*t41
    cdef double t145 = ((1.0/2.0))*t55
    cdef double t146 = t145*t54
    cdef double t147 = ((1.0/2.0))*t60
    cdef double t148 = t147*t59
    cdef double t149 = t10*t33
    cdef double t150 = P[0]*t54
    cdef double t151 = 8.0*t27
    cdef double t152 = -q[4]*t151 + 8.0*q[5]*t24
    cdef double t153 = 1.0/((t32*t32*t32*t32*t32))
    cdef double t154 = t153*t47
    cdef double t155 = t154*t43
    cdef double t156 = P[1]*t39
    cdef double t157 = t156*t59
    cdef double t158 = t153*t43
    cdef double t159 = t152*t158
    cdef double t160 = t10*t39
    cdef double t161 = P[2]*t45
    cdef double t162 = t161*t44
    cdef double t163 = q[4]*t12
    cdef double t164 = q[0]*t4
    cdef double t165 = t34*t38
    cdef double t166 = t19*t34
    cdef double t167 = q[5]*q[9] - t74
    cdef double t168 = P[3]*t63
    cdef double t169 = t28*t76
    cdef double t170 = P[3]*t19
    cdef double t171 = t38*t64
    cdef double t172 = t44*t64
    cdef double t173 = q[3]*t151 - 8.0*q[5]*t22
    cdef double t174 = t161*t49
    cdef double t175 = t158*t173
    cdef double t176 = P[0]*t78
    cdef double t177 = t28*t52
    cdef double t178 = ((1.0/2.0))*t150
    cdef double t179 = t156*t80
    cdef double t180 = ((1.0/2.0))*t157
    cdef double t181 = 3.0*t41
    cdef double t182 = q[3]*t181
    cdef double t183 = q[4]*t182
    cdef double t184 = t41*t46
    cdef double t185 = 6.0*t184
    cdef double t186 = t41*t81
    cdef double t187 = q[3]*t186
    cdef double t188 = -t89 + t90
    cdef double t189 = t170*t28
    cdef double t190 = 8.0*t24
    cdef double t191 = -q[3]*t190 + 8.0*q[4]*t22
    cdef double t192 = t158*t191
    cdef double t193 = t28*t92
    cdef double t194 = P[0]*t93
    cdef double t195 = t156*t94
    cdef double t196 = q[5]*t182
    cdef double t197 = 6.0*t14
    cdef double t198 = 6.0*t15
    cdef double t199 = t197 + t198
    cdef double t200 = q[10]*q[2] - t103
    cdef double t201 = t199*t41
    cdef double t202 = q[1]*t151 - q[2]*t190
    cdef double t203 = t158*t202
    cdef double t204 = t105*t28
    cdef double t205 = P[0]*t106
    cdef double t206 = t107*t156
    cdef double t207 = q[14]*t35
    cdef double t208 = q[14]*t61
    cdef double t209 = q[8]*t56
    cdef double t210 = q[8]*t40
    cdef double t211 = 6.0*q[1]*q[3] - 12.0*t25
    cdef double t212 = -t115 + t116
    cdef double t213 = t211*t41
    cdef double t214 = 2.0*t51
    cdef double t215 = q[11]*t214
    cdef double t216 = -q[0]*t151 + 8.0*q[2]*t22
    cdef double t217 = t158*t216
    cdef double t218 = t118*t28
    cdef double t219 = P[0]*t119
    cdef double t220 = t120*t156
    cdef double t221 = q[2]*q[3]
    cdef double t222 = 6.0*q[2]*q[3] - 12.0*t23
    cdef double t223 = q[1]*q[9] - t126
    cdef double t224 = t222*t41
    cdef double t225 = q[13]*t35
    cdef double t226 = q[13]*t61
    cdef double t227 = q[7]*t56
    cdef double t228 = q[7]*t40
    cdef double t229 = q[10]*t214
    cdef double t230 = q[0]*t190 - 8.0*q[1]*t22
    cdef double t231 = t158*t230
    cdef double t232 = t128*t28
    cdef double t233 = P[0]*t129
    cdef double t234 = t130*t156
    cdef double t235 = P[0]*t177
    cdef double t236 = q[5]*t56
    cdef double t237 = q[5]*t40
    cdef double t238 = q[4]*t56
    cdef double t239 = q[4]*t40
    cdef double t240 = q[5]*t214
    cdef double t241 = q[4]*t214
    cdef double t242 = t156*t52
    cdef double t243 = q[5]*t35
    cdef double t244 = q[5]*t61
    cdef double t245 = q[4]*t35
    cdef double t246 = q[4]*t61
    cdef double t247 = 6.0*t6
    cdef double t248 = -t141 - t247
    cdef double t249 = t50*t75
    cdef double t250 = t248*t41
    cdef double t251 = t145*t78
    cdef double t252 = t147*t80
    cdef double t253 = t154*t72
    cdef double t254 = t153*t72
    cdef double t255 = t173*t254
    cdef double t256 = t161*t75
    cdef double t257 = q[4]*q[5]
    cdef double t258 = q[1]*q[2]
    cdef double t259 = t34*t68
    cdef double t260 = t34*t70
    cdef double t261 = P[3]*t68
    cdef double t262 = P[3]*t169
    cdef double t263 = t64*t76
    cdef double t264 = t64*t70
    cdef double t265 = t161*t76
    cdef double t266 = t191*t254
    cdef double t267 = ((1.0/2.0))*t176
    cdef double t268 = ((1.0/2.0))*t169
    cdef double t269 = ((1.0/2.0))*t179
    cdef double t270 = ((1.0/2.0))*t76
    cdef double t271 = t181*t257
    cdef double t272 = q[4]*t71
    cdef double t273 = 6.0*t25 - 12.0*t26
    cdef double t274 = t273*t41
    cdef double t275 = t261*t28
    cdef double t276 = t202*t254
    cdef double t277 = 6.0*t13
    cdef double t278 = t198 + t277
    cdef double t279 = t278*t41
    cdef double t280 = t216*t254
    cdef double t281 = q[12]*t35
    cdef double t282 = q[12]*t61
    cdef double t283 = q[6]*t56
    cdef double t284 = q[6]*t40
    cdef double t285 = 6.0*q[2]*q[4] - 12.0*t20
    cdef double t286 = t285*t41
    cdef double t287 = q[9]*t214
    cdef double t288 = t230*t254
    cdef double t289 = P[0]*t268
    cdef double t290 = q[3]*t56
    cdef double t291 = q[3]*t40
    cdef double t292 = 2.0*t33*t45
    cdef double t293 = t12*t292
    cdef double t294 = t156*t270
    cdef double t295 = q[3]*t35
    cdef double t296 = q[3]*t61
    cdef double t297 = -t140 - t247
    cdef double t298 = t50*t91
    cdef double t299 = t297*t41
    cdef double t300 = t145*t93
    cdef double t301 = t147*t94
    cdef double t302 = t154*t88
    cdef double t303 = t153*t88
    cdef double t304 = t191*t303
    cdef double t305 = t161*t91
    cdef double t306 = t34*t86
    cdef double t307 = t34*t83
    cdef double t308 = -12.0*t221 + 6.0*t23
    cdef double t309 = t308*t41
    cdef double t310 = P[3]*t193
    cdef double t311 = P[3]*t83
    cdef double t312 = t64*t92
    cdef double t313 = t64*t86
    cdef double t314 = t161*t92
    cdef double t315 = t202*t303
    cdef double t316 = ((1.0/2.0))*t194
    cdef double t317 = ((1.0/2.0))*t193
    cdef double t318 = ((1.0/2.0))*t195
    cdef double t319 = ((1.0/2.0))*t92
    cdef double t320 = 6.0*t20 - 12.0*t21
    cdef double t321 = t320*t41
    cdef double t322 = t28*t311
    cdef double t323 = t216*t303
    cdef double t324 = t197 + t277
    cdef double t325 = t324*t41
    cdef double t326 = t230*t303
    cdef double t327 = P[0]*t317
    cdef double t328 = t156*t319
    cdef double t329 = t95 + t97
    cdef double t330 = 6.0*t1
    cdef double t331 = 6.0*t2
    cdef double t332 = -t330 - t331
    cdef double t333 = t104*t50
    cdef double t334 = t332*t41
    cdef double t335 = t106*t145
    cdef double t336 = t107*t147
    cdef double t337 = t102*t154
    cdef double t338 = t102*t153
    cdef double t339 = t202*t338
    cdef double t340 = t104*t161
    cdef double t341 = P[2]*q[0]
    cdef double t342 = q[1]*t341
    cdef double t343 = q[3]*t96
    cdef double t344 = t101*t34
    cdef double t345 = t34*t99
    cdef double t346 = P[3]*t204
    cdef double t347 = t105*t64
    cdef double t348 = P[3]*t99
    cdef double t349 = t101*t64
    cdef double t350 = t105*t161
    cdef double t351 = t216*t338
    cdef double t352 = ((1.0/2.0))*t205
    cdef double t353 = ((1.0/2.0))*t204
    cdef double t354 = ((1.0/2.0))*t206
    cdef double t355 = ((1.0/2.0))*t105
    cdef double t356 = q[0]*t181
    cdef double t357 = q[1]*t356
    cdef double t358 = 6.0*t186
    cdef double t359 = q[0]*t358
    cdef double t360 = q[2]*t341
    cdef double t361 = t230*t338
    cdef double t362 = q[2]*t356
    cdef double t363 = P[0]*t353
    cdef double t364 = q[2]*t56
    cdef double t365 = q[2]*t40
    cdef double t366 = q[1]*t56
    cdef double t367 = q[1]*t40
    cdef double t368 = q[2]*t214
    cdef double t369 = q[1]*t214
    cdef double t370 = t156*t355
    cdef double t371 = q[2]*t35
    cdef double t372 = q[2]*t61
    cdef double t373 = q[1]*t35
    cdef double t374 = q[1]*t61
    cdef double t375 = 6.0*t0
    cdef double t376 = -t331 - t375
    cdef double t377 = t117*t50
    cdef double t378 = t376*t41
    cdef double t379 = t119*t145
    cdef double t380 = t120*t147
    cdef double t381 = t114*t154
    cdef double t382 = t114*t153
    cdef double t383 = t216*t382
    cdef double t384 = t118*t161
    cdef double t385 = P[2]*t258
    cdef double t386 = t110*t34
    cdef double t387 = t113*t34
    cdef double t388 = P[3]*t232
    cdef double t389 = t128*t64
    cdef double t390 = P[3]*t218
    cdef double t391 = t118*t64
    cdef double t392 = t128*t161
    cdef double t393 = t230*t382
    cdef double t394 = ((1.0/2.0))*t218
    cdef double t395 = ((1.0/2.0))*t232
    cdef double t396 = ((1.0/2.0))*t118
    cdef double t397 = ((1.0/2.0))*t128
    cdef double t398 = t181*t258
    cdef double t399 = P[0]*t394
    cdef double t400 = q[0]*t56
    cdef double t401 = q[0]*t40
    cdef double t402 = t292*t341
    cdef double t403 = t156*t396
    cdef double t404 = q[0]*t35
    cdef double t405 = q[0]*t61
    cdef double t406 = -t330 - t375
    cdef double t407 = t127*t50
    cdef double t408 = t406*t41
    cdef double t409 = t129*t145
    cdef double t410 = t130*t147
    cdef double t411 = t125*t230
    cdef double t412 = t153*t411
    cdef double t413 = t122*t34
    cdef double t414 = P[0]*t395
    cdef double t415 = t124*t34
    cdef double t416 = t156*t397
    cdef double t417 = t133*t145
    cdef double t418 = t22*t34
    cdef double t419 = t24*t418
    cdef double t420 = t27*t418
    cdef double t421 = t135*t145
    cdef double t422 = t24*t27*t34
    cdef double t423 = t138*t27
    cdef double t424 = t133*t50
    cdef double t425 = t135*t50
    cdef double t426 = t133*t147
    cdef double t427 = t135*t147
    g[0] = t17*(q[0]*t11 + q[0]*t5 + t12*t16) + t19*t35 + t38*t40 + t44*t47 + t49*t51 + t52*t53 + t52*t58 + t54*t57 + t59*t62 + t63*t64
    g[1] = t17*(q[1]*t11 + q[1]*t5 + q[4]*t65) + t35*t68 + t40*t70 + t51*t75 + t57*t78 + t62*t80 + t72*t73 + t76*t77 + t76*t79 + t76*t81
    g[2] = t17*(q[2]*t11 + q[2]*t5 + q[5]*t65) + t35*t83 + t40*t86 + t51*t91 + t57*t93 + t62*t94 + t73*t88 + t77*t92 + t79*t92 + t81*t92
    g[3] = t101*t40 + t102*t73 + t104*t51 + t105*t77 + t105*t79 + t105*t81 + t106*t57 + t107*t62 + t17*(q[0]*t65 + q[3]*t95 + q[3]*t97) + t35*t99
    g[4] = t110*t35 + t113*t40 + t114*t73 + t117*t51 + t118*t77 + t118*t79 + t118*t81 + t119*t57 + t120*t62 + t17*(q[1]*t65 + q[4]*t95 + q[4]*t97)
    g[5] = t122*t35 + t124*t40 + t125*t73 + t127*t51 + t128*t77 + t128*t79 + t128*t81 + t129*t57 + t130*t62 + t17*(q[2]*t65 + q[5]*t95 + q[5]*t97)
    g[6] = t133*t57 + t22*t40
    g[7] = t135*t57 + t24*t40
    g[8] = t138*t57 + t27*t40
    g[9] = t133*t51
    g[10] = t135*t51
    g[11] = t138*t51
    g[12] = t133*t62 + t22*t35
    g[13] = t135*t62 + t24*t35
    g[14] = t138*t62 + t27*t35
    H[0] = t10*t19*t63 + t142*t73 + t143*(q[11]*q[4] - t48) + t144*t77 + t144*t79 + t144*t81 + t146*t38 + t148*t19 + t149*t19*t38 + t150*t63 + t152*t155 + t157*t44 + t159*t77 + t159*t79 + t159*t81 + t160*t38*t44 + 2.0*t162*t49 + t17*(P[2]*t6 + t0*t4 + t139)
    H[1] = H[15] = 6.0*q[4]*t187 + t143*t167 + t146*t70 + t148*t68 + t155*t173 + t162*t75 + t163*t185 + t165*t68 + t166*t70 + t168*t68 + t169*t170 + t169*t178 + t17*(q[1]*t164 + t163) + t171*t76 + t172*t70 + t174*t76 + t175*t77 + t175*t79 + t175*t81 + t176*t177 + t179*t52 + t180*t76 + t183*t53 + t183*t58
    H[2] = H[30] = t12*t184*t71 + t143*t188 + t146*t86 + t148*t83 + t155*t191 + t162*t91 + t165*t83 + t166*t86 + t168*t83 + t17*(q[2]*t164 + q[5]*t12) + t171*t92 + t172*t86 + t174*t92 + t177*t194 + t178*t193 + t180*t92 + t187*t71 + t189*t92 + t192*t77 + t192*t79 + t192*t81 + t195*t52 + t196*t53 + t196*t58
    H[3] = H[45] = t101*t146 + t101*t166 + t101*t172 + t104*t162 + t105*t171 + t105*t174 + t105*t180 + t105*t189 + t143*t200 + t148*t99 + t155*t202 + t165*t99 + t168*t99 + t17*(P[2]*t13 + t10*t13 + t65) + t177*t205 + t178*t204 + t199*t73 + t201*t77 + t201*t79 + t201*t81 + t203*t77 + t203*t79 + t203*t81 + t206*t52
    H[4] = H[60] = t110*t148 + t110*t165 + t110*t168 + t113*t146 + t113*t166 + t113*t172 + t117*t162 + t118*t171 + t118*t174 + t118*t180 + t118*t189 + t143*t212 + t155*t216 + t17*(P[3]*t137 + P[2]*t26) + t177*t219 + t178*t218 + t207 + t208 + t209 + t210 + t211*t73 + t213*t77 + t213*t79 + t213*t81 + t215 + t217*t77 + t217*t79 + t217*t81 + t220*t52
    H[5] = H[75] = t122*t148 + t122*t165 + t122*t168 + t124*t146 + t124*t166 + t124*t172 + t127*t162 + t128*t171 + t128*t174 + t128*t180 + t128*t189 + t143*t223 + t155*t230 + t17*(P[3]*t134 + P[2]*t221) + t177*t233 + t178*t232 + t222*t73 + t224*t77 + t224*t79 + t224*t81 - t225 - t226 - t227 - t228 - t229 + t231*t77 + t231*t79 + t231*t81 + t234*t52
    H[6] = H[90] = t133*t235 + t146*t22 + t166*t22 + t172*t22
    H[7] = H[105] = t135*t235 + t146*t24 + t166*t24 + t172*t24 - t236 - t237
    H[8] = H[120] = t138*t235 + t146*t27 + t166*t27 + t172*t27 + t238 + t239
    H[9] = H[135] = t133*t162 + t143*t22
    H[10] = H[150] = t135*t162 + t143*t24 - t240
    H[11] = H[165] = t138*t162 + t143*t27 + t241
    H[12] = H[180] = t133*t242 + t148*t22 + t165*t22 + t168*t22
    H[13] = H[195] = t135*t242 + t148*t24 + t165*t24 + t168*t24 - t243 - t244
    H[14] = H[210] = t138*t242 + t148*t27 + t165*t27 + t168*t27 + t245 + t246
    H[16] = t10*t169*t68 + t149*t68*t70 + t160*t70*t76 + t167*t249 + t169*t176 + t17*(P[2]*t7 + t1*t4 + t139) + t173*t253 + t179*t76 + t248*t73 + t250*t77 + t250*t79 + t250*t81 + t251*t70 + t252*t68 + t255*t77 + t255*t79 + t255*t81 + 2.0*t256*t76
    H[17] = H[31] = t17*(P[2]*t257 + t258*t4) + t186*t272 + t188*t249 + t191*t253 + t193*t261 + t193*t267 + t194*t268 + t195*t270 + t251*t86 + t252*t83 + t256*t92 + t259*t86 + t260*t83 + t262*t83 + t263*t86 + t264*t92 + t265*t91 + t266*t77 + t266*t79 + t266*t81 + t269*t92 + t271*t53 + t271*t58 + t272*t73
    H[18] = H[46] = t101*t251 + t101*t259 + t101*t263 + t104*t265 + t105*t256 + t105*t264 + t105*t269 + t105*t275 + t17*(P[3]*t136 + P[2]*t25) + t200*t249 + t202*t253 + t204*t267 + t205*t268 + t206*t270 - t207 - t208 - t209 - t210 - t215 + t252*t99 + t260*t99 + t262*t99 + t273*t73 + t274*t77 + t274*t79 + t274*t81 + t276*t77 + t276*t79 + t276*t81
    H[19] = H[61] = t110*t252 + t110*t260 + t110*t262 + t113*t251 + t113*t259 + t113*t263 + t117*t265 + t118*t256 + t118*t264 + t118*t269 + t118*t275 + t17*(P[2]*t14 + t10*t14 + t65) + t212*t249 + t216*t253 + t218*t267 + t219*t268 + t220*t270 + t278*t73 + t279*t77 + t279*t79 + t279*t81 + t280*t77 + t280*t79 + t280*t81
    H[20] = H[76] = t122*t252 + t122*t260 + t122*t262 + t124*t251 + t124*t259 + t124*t263 + t127*t265 + t128*t256 + t128*t264 + t128*t269 + t128*t275 + t17*(P[3]*t132 + P[2]*t21) + t223*t249 + t230*t253 + t232*t267 + t233*t268 + t234*t270 + t281 + t282 + t283 + t284 + t285*t73 + t286*t77 + t286*t79 + t286*t81 + t287 + t288*t77 + t288*t79 + t288*t81
    H[21] = H[91] = t133*t289 + t22*t251 + t22*t259 + t22*t263 + t236 + t237
    H[22] = H[106] = t135*t289 + t24*t251 + t24*t259 + t24*t263
    H[23] = H[121] = t138*t289 + t251*t27 + t259*t27 + t263*t27 - t290 - t291
    H[24] = H[136] = t133*t265 + t22*t249 + t240
    H[25] = H[151] = t135*t265 + t24*t249
    H[26] = H[166] = t138*t265 + t249*t27 - t293
    H[27] = H[181] = t133*t294 + t22*t252 + t22*t260 + t22*t262 + t243 + t244
    H[28] = H[196] = t135*t294 + t24*t252 + t24*t260 + t24*t262
    H[29] = H[211] = t138*t294 + t252*t27 + t260*t27 + t262*t27 - t295 - t296
    H[32] = t10*t193*t83 + t149*t83*t86 + t160*t86*t92 + t17*(P[2]*t8 + t139 + t2*t4) + t188*t298 + t191*t302 + t193*t194 + t195*t92 + t297*t73 + t299*t77 + t299*t79 + t299*t81 + t300*t86 + t301*t83 + t304*t77 + t304*t79 + t304*t81 + 2.0*t305*t92
    H[33] = H[47] = t101*t300 + t101*t307 + t101*t312 + t104*t314 + t105*t305 + t105*t313 + t105*t318 + t17*(2.0*P[3]*t221 + P[2]*t23) + t200*t298 + t202*t302 + t204*t311 + t204*t316 + t205*t317 + t206*t319 + t225 + t226 + t227 + t228 + t229 + t301*t99 + t306*t99 + t308*t73 + t309*t77 + t309*t79 + t309*t81 + t310*t99 + t315*t77 + t315*t79 + t315*t81
    H[34] = H[62] = t110*t301 + t110*t306 + t110*t310 + t113*t300 + t113*t307 + t113*t312 + t117*t314 + t118*t305 + t118*t313 + t118*t318 + t118*t322 + t17*(P[3]*t131 + P[2]*t20) + t212*t298 + t216*t302 + t218*t316 + t219*t317 + t220*t319 - t281 - t282 - t283 - t284 - t287 + t320*t73 + t321*t77 + t321*t79 + t321*t81 + t323*t77 + t323*t79 + t323*t81
    H[35] = H[77] = t122*t301 + t122*t306 + t122*t310 + t124*t300 + t124*t307 + t124*t312 + t127*t314 + t128*t305 + t128*t313 + t128*t318 + t128*t322 + t17*(P[2]*t15 + t10*t15 + t65) + t223*t298 + t230*t302 + t232*t316 + t233*t317 + t234*t319 + t324*t73 + t325*t77 + t325*t79 + t325*t81 + t326*t77 + t326*t79 + t326*t81
    H[36] = H[92] = t133*t327 + t22*t300 + t22*t307 + t22*t312 - t238 - t239
    H[37] = H[107] = t135*t327 + t24*t300 + t24*t307 + t24*t312 + t290 + t291
    H[38] = H[122] = t138*t327 + t27*t300 + t27*t307 + t27*t312
    H[39] = H[137] = t133*t314 + t22*t298 - t241
    H[40] = H[152] = t135*t314 + t24*t298 + t293
    H[41] = H[167] = t138*t314 + t27*t298
    H[42] = H[182] = t133*t328 + t22*t301 + t22*t306 + t22*t310 - t245 - t246
    H[43] = H[197] = t135*t328 + t24*t301 + t24*t306 + t24*t310 + t295 + t296
    H[44] = H[212] = t138*t328 + t27*t301 + t27*t306 + t27*t310
    H[48] = t10*t204*t99 + t101*t105*t160 + t101*t149*t99 + t101*t335 + t105*t206 + 2.0*t105*t340 + t17*(P[2]*t0 + t329 + t6*t96) + t200*t333 + t202*t337 + t204*t205 + t332*t73 + t334*t77 + t334*t79 + t334*t81 + t336*t99 + t339*t77 + t339*t79 + t339*t81
    H[49] = H[63] = q[1]*t359 + t110*t336 + t110*t344 + t110*t346 + t113*t335 + t113*t345 + t113*t347 + t117*t350 + t118*t340 + t118*t349 + t118*t354 + t17*(q[4]*t343 + t342) + t185*t342 + t212*t333 + t216*t337 + t218*t348 + t218*t352 + t219*t353 + t220*t355 + t351*t77 + t351*t79 + t351*t81 + t357*t53 + t357*t58
    H[50] = H[78] = q[2]*t359 + t122*t336 + t122*t344 + t122*t346 + t124*t335 + t124*t345 + t124*t347 + t127*t350 + t128*t340 + t128*t349 + t128*t354 + t17*(q[5]*t343 + t360) + t185*t360 + t223*t333 + t230*t337 + t232*t348 + t232*t352 + t233*t353 + t234*t355 + t361*t77 + t361*t79 + t361*t81 + t362*t53 + t362*t58
    H[51] = H[93] = t133*t363 + t22*t335 + t22*t345 + t22*t347
    H[52] = H[108] = t135*t363 + t24*t335 + t24*t345 + t24*t347 + t364 + t365
    H[53] = H[123] = t138*t363 + t27*t335 + t27*t345 + t27*t347 - t366 - t367
    H[54] = H[138] = t133*t350 + t22*t333
    H[55] = H[153] = t135*t350 + t24*t333 + t368
    H[56] = H[168] = t138*t350 + t27*t333 - t369
    H[57] = H[183] = t133*t370 + t22*t336 + t22*t344 + t22*t346
    H[58] = H[198] = t135*t370 + t24*t336 + t24*t344 + t24*t346 + t371 + t372
    H[59] = H[213] = t138*t370 + t27*t336 + t27*t344 + t27*t346 - t373 - t374
    H[64] = t10*t110*t218 + t110*t113*t149 + t110*t380 + t113*t118*t160 + t113*t379 + 2.0*t117*t384 + t118*t220 + t17*(P[2]*t1 + t329 + t7*t96) + t212*t377 + t216*t381 + t218*t219 + t376*t73 + t378*t77 + t378*t79 + t378*t81 + t383*t77 + t383*t79 + t383*t81
    H[65] = H[79] = t110*t388 + t113*t389 + t117*t392 + t122*t380 + t122*t387 + t122*t390 + t124*t379 + t124*t386 + t124*t391 + t127*t384 + t17*(t257*t96 + t385) + t185*t385 + t219*t395 + t220*t397 + t223*t377 + t230*t381 + t233*t394 + t234*t396 + t258*t358 + t393*t77 + t393*t79 + t393*t81 + t398*t53 + t398*t58
    H[66] = H[94] = t133*t399 + t22*t379 + t22*t386 + t22*t391 - t364 - t365
    H[67] = H[109] = t135*t399 + t24*t379 + t24*t386 + t24*t391
    H[68] = H[124] = t138*t399 + t27*t379 + t27*t386 + t27*t391 + t400 + t401
    H[69] = H[139] = t133*t384 + t22*t377 - t368
    H[70] = H[154] = t135*t384 + t24*t377
    H[71] = H[169] = t138*t384 + t27*t377 + t402
    H[72] = H[184] = t133*t403 + t22*t380 + t22*t387 + t22*t390 - t371 - t372
    H[73] = H[199] = t135*t403 + t24*t380 + t24*t387 + t24*t390
    H[74] = H[214] = t138*t403 + t27*t380 + t27*t387 + t27*t390 + t404 + t405
    H[80] = t10*t122*t232 + t122*t124*t149 + t122*t410 + t124*t128*t160 + t124*t409 + 2.0*t127*t392 + t128*t234 + t154*t411 + t17*(P[2]*t2 + t329 + t8*t96) + t223*t407 + t232*t233 + t406*t73 + t408*t77 + t408*t79 + t408*t81 + t412*t77 + t412*t79 + t412*t81
    H[81] = H[95] = t133*t414 + t22*t389 + t22*t409 + t22*t413 + t366 + t367
    H[82] = H[110] = t135*t414 + t24*t389 + t24*t409 + t24*t413 - t400 - t401
    H[83] = H[125] = t138*t414 + t27*t389 + t27*t409 + t27*t413
    H[84] = H[140] = t133*t392 + t22*t407 + t369
    H[85] = H[155] = t135*t392 + t24*t407 - t402
    H[86] = H[170] = t138*t392 + t27*t407
    H[87] = H[185] = t133*t416 + t22*t388 + t22*t410 + t22*t415 + t373 + t374
    H[88] = H[200] = t135*t416 + t24*t388 + t24*t410 + t24*t415 - t404 - t405
    H[89] = H[215] = t138*t416 + t27*t388 + t27*t410 + t27*t415
    H[96] = t22*t417
    H[97] = H[111] = t24*t417
    H[98] = H[126] = t27*t417
    H[99] = H[141] = 0.0
    H[100] = H[156] = 0.0
    H[101] = H[171] = 0.0
    H[102] = H[186] = t30*t34
    H[103] = H[201] = t419
    H[104] = H[216] = t420
    H[112] = t24*t421
    H[113] = H[127] = t27*t421
    H[114] = H[142] = 0.0
    H[115] = H[157] = 0.0
    H[116] = H[172] = 0.0
    H[117] = H[187] = t419
    H[118] = H[202] = t31*t34
    H[119] = H[217] = t422
    H[128] = t145*t423
    H[129] = H[143] = 0.0
    H[130] = H[158] = 0.0
    H[131] = H[173] = 0.0
    H[132] = H[188] = t420
    H[133] = H[203] = t422
    H[134] = H[218] = t29*t34
    H[144] = t22*t424
    H[145] = H[159] = t24*t424
    H[146] = H[174] = t27*t424
    H[147] = H[189] = 0.0
    H[148] = H[204] = 0.0
    H[149] = H[219] = 0.0
    H[160] = t24*t425
    H[161] = H[175] = t27*t425
    H[162] = H[190] = 0.0
    H[163] = H[205] = 0.0
    H[164] = H[220] = 0.0
    H[176] = t423*t50
    H[177] = H[191] = 0.0
    H[178] = H[206] = 0.0
    H[179] = H[221] = 0.0
    H[192] = t22*t426
    H[193] = H[207] = t24*t426
    H[194] = H[222] = t27*t426
    H[208] = t24*t427
    H[209] = H[223] = t27*t427
    H[224] = t147*t423

cdef inline void _energy_hessian_lanes(const_double_restrict q, const_double_restrict P, double_restrict g, double_restrict H) noexcept nogil:
    # ∂W/∂q (15) and ∂²W/∂q² (15×15, row-major, symmetric) at 4 points, [slot][point]; 2259 operations a point
    cdef double t0
    cdef double t1
    cdef double t2
    cdef double t3
    cdef double t4
    cdef double t5
    cdef double t6
    cdef double t7
    cdef double t8
    cdef double t9
    cdef double t10
    cdef double t11
    cdef double t12
    cdef double t13
    cdef double t14
    cdef double t15
    cdef double t16
    cdef double t17
    cdef double t18
    cdef double t19
    cdef double t20
    cdef double t21
    cdef double t22
    cdef double t23
    cdef double t24
    cdef double t25
    cdef double t26
    cdef double t27
    cdef double t28
    cdef double t29
    cdef double t30
    cdef double t31
    cdef double t32
    cdef double t33
    cdef double t34
    cdef double t35
    cdef double t36
    cdef double t37
    cdef double t38
    cdef double t39
    cdef double t40
    cdef double t41
    cdef double t42
    cdef double t43
    cdef double t44
    cdef double t45
    cdef double t46
    cdef double t47
    cdef double t48
    cdef double t49
    cdef double t50
    cdef double t51
    cdef double t52
    cdef double t53
    cdef double t54
    cdef double t55
    cdef double t56
    cdef double t57
    cdef double t58
    cdef double t59
    cdef double t60
    cdef double t61
    cdef double t62
    cdef double t63
    cdef double t64
    cdef double t65
    cdef double t66
    cdef double t67
    cdef double t68
    cdef double t69
    cdef double t70
    cdef double t71
    cdef double t72
    cdef double t73
    cdef double t74
    cdef double t75
    cdef double t76
    cdef double t77
    cdef double t78
    cdef double t79
    cdef double t80
    cdef double t81
    cdef double t82
    cdef double t83
    cdef double t84
    cdef double t85
    cdef double t86
    cdef double t87
    cdef double t88
    cdef double t89
    cdef double t90
    cdef double t91
    cdef double t92
    cdef double t93
    cdef double t94
    cdef double t95
    cdef double t96
    cdef double t97
    cdef double t98
    cdef double t99
    cdef double t100
    cdef double t101
    cdef double t102
    cdef double t103
    cdef double t104
    cdef double t105
    cdef double t106
    cdef double t107
    cdef double t108
    cdef double t109
    cdef double t110
    cdef double t111
    cdef double t112
    cdef double t113
    cdef double t114
    cdef double t115
    cdef double t116
    cdef double t117
    cdef double t118
    cdef double t119
    cdef double t120
    cdef double t121
    cdef double t122
    cdef double t123
    cdef double t124
    cdef double t125
    cdef double t126
    cdef double t127
    cdef double t128
    cdef double t129
    cdef double t130
    cdef double t131
    cdef double t132
    cdef double t133
    cdef double t134
    cdef double t135
    cdef double t136
    cdef double t137
    cdef double t138
    cdef double t139
    cdef double t140
    cdef double t141
    cdef double t142
    cdef double t143
    cdef double t144
    cdef double t145
    cdef double t146
    cdef double t147
    cdef double t148
    cdef double t149
    cdef double t150
    cdef double t151
    cdef double t152
    cdef double t153
    cdef double t154
    cdef double t155
    cdef double t156
    cdef double t157
    cdef double t158
    cdef double t159
    cdef double t160
    cdef double t161
    cdef double t162
    cdef double t163
    cdef double t164
    cdef double t165
    cdef double t166
    cdef double t167
    cdef double t168
    cdef double t169
    cdef double t170
    cdef double t171
    cdef double t172
    cdef double t173
    cdef double t174
    cdef double t175
    cdef double t176
    cdef double t177
    cdef double t178
    cdef double t179
    cdef double t180
    cdef double t181
    cdef double t182
    cdef double t183
    cdef double t184
    cdef double t185
    cdef double t186
    cdef double t187
    cdef double t188
    cdef double t189
    cdef double t190
    cdef double t191
    cdef double t192
    cdef double t193
    cdef double t194
    cdef double t195
    cdef double t196
    cdef double t197
    cdef double t198
    cdef double t199
    cdef double t200
    cdef double t201
    cdef double t202
    cdef double t203
    cdef double t204
    cdef double t205
    cdef double t206
    cdef double t207
    cdef double t208
    cdef double t209
    cdef double t210
    cdef double t211
    cdef double t212
    cdef double t213
    cdef double t214
    cdef double t215
    cdef double t216
    cdef double t217
    cdef double t218
    cdef double t219
    cdef double t220
    cdef double t221
    cdef double t222
    cdef double t223
    cdef double t224
    cdef double t225
    cdef double t226
    cdef double t227
    cdef double t228
    cdef double t229
    cdef double t230
    cdef double t231
    cdef double t232
    cdef double t233
    cdef double t234
    cdef double t235
    cdef double t236
    cdef double t237
    cdef double t238
    cdef double t239
    cdef double t240
    cdef double t241
    cdef double t242
    cdef double t243
    cdef double t244
    cdef double t245
    cdef double t246
    cdef double t247
    cdef double t248
    cdef double t249
    cdef double t250
    cdef double t251
    cdef double t252
    cdef double t253
    cdef double t254
    cdef double t255
    cdef double t256
    cdef double t257
    cdef double t258
    cdef double t259
    cdef double t260
    cdef double t261
    cdef double t262
    cdef double t263
    cdef double t264
    cdef double t265
    cdef double t266
    cdef double t267
    cdef double t268
    cdef double t269
    cdef double t270
    cdef double t271
    cdef double t272
    cdef double t273
    cdef double t274
    cdef double t275
    cdef double t276
    cdef double t277
    cdef double t278
    cdef double t279
    cdef double t280
    cdef double t281
    cdef double t282
    cdef double t283
    cdef double t284
    cdef double t285
    cdef double t286
    cdef double t287
    cdef double t288
    cdef double t289
    cdef double t290
    cdef double t291
    cdef double t292
    cdef double t293
    cdef double t294
    cdef double t295
    cdef double t296
    cdef double t297
    cdef double t298
    cdef double t299
    cdef double t300
    cdef double t301
    cdef double t302
    cdef double t303
    cdef double t304
    cdef double t305
    cdef double t306
    cdef double t307
    cdef double t308
    cdef double t309
    cdef double t310
    cdef double t311
    cdef double t312
    cdef double t313
    cdef double t314
    cdef double t315
    cdef double t316
    cdef double t317
    cdef double t318
    cdef double t319
    cdef double t320
    cdef double t321
    cdef double t322
    cdef double t323
    cdef double t324
    cdef double t325
    cdef double t326
    cdef double t327
    cdef double t328
    cdef double t329
    cdef double t330
    cdef double t331
    cdef double t332
    cdef double t333
    cdef double t334
    cdef double t335
    cdef double t336
    cdef double t337
    cdef double t338
    cdef double t339
    cdef double t340
    cdef double t341
    cdef double t342
    cdef double t343
    cdef double t344
    cdef double t345
    cdef double t346
    cdef double t347
    cdef double t348
    cdef double t349
    cdef double t350
    cdef double t351
    cdef double t352
    cdef double t353
    cdef double t354
    cdef double t355
    cdef double t356
    cdef double t357
    cdef double t358
    cdef double t359
    cdef double t360
    cdef double t361
    cdef double t362
    cdef double t363
    cdef double t364
    cdef double t365
    cdef double t366
    cdef double t367
    cdef double t368
    cdef double t369
    cdef double t370
    cdef double t371
    cdef double t372
    cdef double t373
    cdef double t374
    cdef double t375
    cdef double t376
    cdef double t377
    cdef double t378
    cdef double t379
    cdef double t380
    cdef double t381
    cdef double t382
    cdef double t383
    cdef double t384
    cdef double t385
    cdef double t386
    cdef double t387
    cdef double t388
    cdef double t389
    cdef double t390
    cdef double t391
    cdef double t392
    cdef double t393
    cdef double t394
    cdef double t395
    cdef double t396
    cdef double t397
    cdef double t398
    cdef double t399
    cdef double t400
    cdef double t401
    cdef double t402
    cdef double t403
    cdef double t404
    cdef double t405
    cdef double t406
    cdef double t407
    cdef double t408
    cdef double t409
    cdef double t410
    cdef double t411
    cdef double t412
    cdef double t413
    cdef double t414
    cdef double t415
    cdef double t416
    cdef double t417
    cdef double t418
    cdef double t419
    cdef double t420
    cdef double t421
    cdef double t422
    cdef double t423
    cdef double t424
    cdef double t425
    cdef double t426
    cdef double t427
    cdef int lane
    for lane in range(4):
        t0 = (q[0 + lane]*q[0 + lane])
        t1 = (q[100 + lane]*q[100 + lane])
        t2 = (q[200 + lane]*q[200 + lane])
        t3 = ((1.0/2.0))*t0 + ((1.0/2.0))*t1 + ((1.0/2.0))*t2 + (-1.0/2.0)
        t4 = 2.0*P[0]
        t5 = t3*t4
        t6 = (q[300 + lane]*q[300 + lane])
        t7 = (q[400 + lane]*q[400 + lane])
        t8 = (q[500 + lane]*q[500 + lane])
        t9 = ((1.0/2.0))*t6 + ((1.0/2.0))*t7 + ((1.0/2.0))*t8 + (-1.0/2.0)
        t10 = 2.0*P[3]
        t11 = t10*t9
        t12 = P[2]*q[300 + lane]
        t13 = q[0 + lane]*q[300 + lane]
        t14 = q[100 + lane]*q[400 + lane]
        t15 = q[200 + lane]*q[500 + lane]
        t16 = t13 + t14 + t15
        t17 = 6.0/(P[4]*P[4])
        t18 = q[1300 + lane]*q[500 + lane]
        t19 = q[1400 + lane]*q[400 + lane] - t18
        t20 = q[100 + lane]*q[500 + lane]
        t21 = q[200 + lane]*q[400 + lane]
        t22 = t20 - t21
        t23 = q[0 + lane]*q[500 + lane]
        t24 = q[200 + lane]*q[300 + lane] - t23
        t25 = q[0 + lane]*q[400 + lane]
        t26 = q[100 + lane]*q[300 + lane]
        t27 = t25 - t26
        t28 = q[600 + lane]*t22 + q[700 + lane]*t24 + q[800 + lane]*t27
        t29 = (t27*t27)
        t30 = (t22*t22)
        t31 = (t24*t24)
        t32 = t29 + t30 + t31
        t33 = 1.0/((t32*t32*t32))
        t34 = P[3]*t33
        t35 = t28*t34
        t36 = q[400 + lane]*q[800 + lane]
        t37 = q[500 + lane]*q[700 + lane]
        t38 = t36 - t37
        t39 = q[1200 + lane]*t22 + q[1300 + lane]*t24 + q[1400 + lane]*t27
        t40 = t34*t39
        t41 = 1.0/((t32*t32*t32*t32))
        t42 = 6.0*t27
        t43 = -q[400 + lane]*t42 + 6.0*q[500 + lane]*t24
        t44 = t41*t43
        t45 = q[1000 + lane]*t24 + q[1100 + lane]*t27 + q[900 + lane]*t22
        t46 = (t45*t45)
        t47 = P[2]*t46
        t48 = q[1000 + lane]*q[500 + lane]
        t49 = 2.0*q[1100 + lane]*q[400 + lane] - 2.0*t48
        t50 = P[2]*t33
        t51 = t45*t50
        t52 = ((1.0/2.0))*t44
        t53 = P[0]*(t28*t28)
        t54 = 2.0*t36 - 2.0*t37
        t55 = P[0]*t33
        t56 = t28*t55
        t57 = ((1.0/2.0))*t56
        t58 = P[1]*(t39*t39)
        t59 = 2.0*q[1400 + lane]*q[400 + lane] - 2.0*t18
        t60 = P[1]*t33
        t61 = t39*t60
        t62 = ((1.0/2.0))*t61
        t63 = t28*t44
        t64 = P[3]*t39
        t65 = P[2]*t16
        t66 = q[1200 + lane]*q[500 + lane]
        t67 = q[1400 + lane]*q[300 + lane]
        t68 = t66 - t67
        t69 = q[300 + lane]*q[800 + lane]
        t70 = q[500 + lane]*q[600 + lane] - t69
        t71 = 6.0*q[500 + lane]
        t72 = q[300 + lane]*t42 - t22*t71
        t73 = t41*t47
        t74 = q[1100 + lane]*q[300 + lane]
        t75 = 2.0*q[500 + lane]*q[900 + lane] - 2.0*t74
        t76 = t41*t72
        t77 = ((1.0/2.0))*t53
        t78 = 2.0*q[500 + lane]*q[600 + lane] - 2.0*t69
        t79 = ((1.0/2.0))*t58
        t80 = 2.0*t66 - 2.0*t67
        t81 = t28*t64
        t82 = q[1200 + lane]*q[400 + lane]
        t83 = q[1300 + lane]*q[300 + lane] - t82
        t84 = q[300 + lane]*q[700 + lane]
        t85 = q[400 + lane]*q[600 + lane]
        t86 = t84 - t85
        t87 = 6.0*t24
        t88 = -q[300 + lane]*t87 + 6.0*q[400 + lane]*t22
        t89 = q[400 + lane]*q[900 + lane]
        t90 = q[1000 + lane]*q[300 + lane]
        t91 = -2.0*t89 + 2.0*t90
        t92 = t41*t88
        t93 = 2.0*t84 - 2.0*t85
        t94 = 2.0*q[1300 + lane]*q[300 + lane] - 2.0*t82
        t95 = t10*t3
        t96 = 2.0*P[1]
        t97 = t9*t96
        t98 = q[100 + lane]*q[1400 + lane]
        t99 = q[1300 + lane]*q[200 + lane] - t98
        t100 = q[100 + lane]*q[800 + lane]
        t101 = q[200 + lane]*q[700 + lane] - t100
        t102 = q[100 + lane]*t42 - q[200 + lane]*t87
        t103 = q[100 + lane]*q[1100 + lane]
        t104 = 2.0*q[1000 + lane]*q[200 + lane] - 2.0*t103
        t105 = t102*t41
        t106 = 2.0*q[200 + lane]*q[700 + lane] - 2.0*t100
        t107 = 2.0*q[1300 + lane]*q[200 + lane] - 2.0*t98
        t108 = q[0 + lane]*q[1400 + lane]
        t109 = q[1200 + lane]*q[200 + lane]
        t110 = t108 - t109
        t111 = q[0 + lane]*q[800 + lane]
        t112 = q[200 + lane]*q[600 + lane]
        t113 = t111 - t112
        t114 = -q[0 + lane]*t42 + 6.0*q[200 + lane]*t22
        t115 = q[200 + lane]*q[900 + lane]
        t116 = q[0 + lane]*q[1100 + lane]
        t117 = -2.0*t115 + 2.0*t116
        t118 = t114*t41
        t119 = 2.0*t111 - 2.0*t112
        t120 = 2.0*t108 - 2.0*t109
        t121 = q[0 + lane]*q[1300 + lane]
        t122 = q[100 + lane]*q[1200 + lane] - t121
        t123 = q[0 + lane]*q[700 + lane]
        t124 = q[100 + lane]*q[600 + lane] - t123
        t125 = q[0 + lane]*t87 - 6.0*q[100 + lane]*t22
        t126 = q[0 + lane]*q[1000 + lane]
        t127 = 2.0*q[100 + lane]*q[900 + lane] - 2.0*t126
        t128 = t125*t41
        t129 = 2.0*q[100 + lane]*q[600 + lane] - 2.0*t123
        t130 = 2.0*q[100 + lane]*q[1200 + lane] - 2.0*t121
        t131 = 2.0*t21
        t132 = 2.0*t20
        t133 = -t131 + t132
        t134 = 2.0*t23
        t135 = 2.0*q[200 + lane]*q[300 + lane] - t134
        t136 = 2.0*t26
        t137 = 2.0*t25
        t138 = -t136 + t137
        t139 = t11 + t5
        t140 = 6.0*t7
        t141 = 6.0*t8
        t142 = -t140 - t141
        t143 = t49*t50
        t144 = t142*t41
        t145 = ((1.0/2.0))*t55
        t146 = t145*t54
        t147 = ((1.0/2.0))*t60
        t148 = t147*t59
        t149 = t10*t33
        t150 = P[0]*t54
        t151 = 8.0*t27
        t152 = -q[400 + lane]*t151 + 8.0*q[500 + lane]*t24
        t153 = 1.0/((t32*t32*t32*t32*t32))
        t154 = t153*t47
        t155 = t154*t43
        t156 = P[1]*t39
        t157 = t156*t59
        t158 = t153*t43
        t159 = t152*t158
        t160 = t10*t39
        t161 = P[2]*t45
        t162 = t161*t44
        t163 = q[400 + lane]*t12
        t164 = q[0 + lane]*t4
        t165 = t34*t38
        t166 = t19*t34
        t167 = q[500 + lane]*q[900 + lane] - t74
        t168 = P[3]*t63
        t169 = t28*t76
        t170 = P[3]*t19
        t171 = t38*t64
        t172 = t44*t64
        t173 = q[300 + lane]*t151 - 8.0*q[500 + lane]*t22
        t174 = t161*t49
        t175 = t158*t173
        t176 = P[0]*t78
        t177 = t28*t52
        t178 = ((1.0/2.0))*t150
        t179 = t156*t80
        t180 = ((1.0/2.0))*t157
        t181 = 3.0*t41
        t182 = q[300 + lane]*t181
        t183 = q[400 + lane]*t182
        t184 = t41*t46
        t185 = 6.0*t184
        t186 = t41*t81
        t187 = q[300 + lane]*t186
        t188 = -t89 + t90
        t189 = t170*t28
        t190 = 8.0*t24
        t191 = -q[300 + lane]*t190 + 8.0*q[400 + lane]*t22
        t192 = t158*t191
        t193 = t28*t92
        t194 = P[0]*t93
        t195 = t156*t94
        t196 = q[500 + lane]*t182
        t197 = 6.0*t14
        t198 = 6.0*t15
        t199 = t197 + t198
        t200 = q[1000 + lane]*q[200 + lane] - t103
        t201 = t199*t41
        t202 = q[100 + lane]*t151 - q[200 + lane]*t190
        t203 = t158*t202
        t204 = t105*t28
        t205 = P[0]*t106
        t206 = t107*t156
        t207 = q[1400 + lane]*t35
        t208 = q[1400 + lane]*t61
        t209 = q[800 + lane]*t56
        t210 = q[800 + lane]*t40
        t211 = 6.0*q[100 + lane]*q[300 + lane] - 12.0*t25
        t212 = -t115 + t116
        t213 = t211*t41
        t214 = 2.0*t51
        t215 = q[1100 + lane]*t214
        t216 = -q[0 + lane]*t151 + 8.0*q[200 + lane]*t22
        t217 = t158*t216
        t218 = t118*t28
        t219 = P[0]*t119
        t220 = t120*t156
        t221 = q[200 + lane]*q[300 + lane]
        t222 = 6.0*q[200 + lane]*q[300 + lane] - 12.0*t23
        t223 = q[100 + lane]*q[900 + lane] - t126
        t224 = t222*t41
        t225 = q[1300 + lane]*t35
        t226 = q[1300 + lane]*t61
        t227 = q[700 + lane]*t56
        t228 = q[700 + lane]*t40
        t229 = q[1000 + lane]*t214
        t230 = q[0 + lane]*t190 - 8.0*q[100 + lane]*t22
        t231 = t158*t230
        t232 = t128*t28
        t233 = P[0]*t129
        t234 = t130*t156
        t235 = P[0]*t177
        t236 = q[500 + lane]*t56
        t237 = q[500 + lane]*t40
        t238 = q[400 + lane]*t56
        t239 = q[400 + lane]*t40
        t240 = q[500 + lane]*t214
        t241 = q[400 + lane]*t214
        t242 = t156*t52
        t243 = q[500 + lane]*t35
        t244 = q[500 + lane]*t61
        t245 = q[400 + lane]*t35
        t246 = q[400 + lane]*t61
        t247 = 6.0*t6
        t248 = -t141 - t247
        t249 = t50*t75
        t250 = t248*t41
        t251 = t145*t78
        t252 = t147*t80
        t253 = t154*t72
        t254 = t153*t72
        t255 = t173*t254
        t256 = t161*t75
        t257 = q[400 + lane]*q[500 + lane]
        t258 = q[100 + lane]*q[200 + lane]
        t259 = t34*t68
        t260 = t34*t70
        t261 = P[3]*t68
        t262 = P[3]*t169
        t263 = t64*t76
        t264 = t64*t70
        t265 = t161*t76
        t266 = t191*t254
        t267 = ((1.0/2.0))*t176
        t268 = ((1.0/2.0))*t169
        t269 = ((1.0/2.0))*t179
        t270 = ((1.0/2.0))*t76
        t271 = t181*t257
        t272 = q[400 + lane]*t71
        t273 = 6.0*t25 - 12.0*t26
        t274 = t273*t41
        t275 = t261*t28
        t276 = t202*t254
        t277 = 6.0*t13
        t278 = t198 + t277
        t279 = t278*t41
        t280 = t216*t254
        t281 = q[1200 + lane]*t35
        t282 = q[1200 + lane]*t61
        t283 = q[600 + lane]*t56
        t284 = q[600 + lane]*t40
        t285 = 6.0*q[200 + lane]*q[400 + lane] - 12.0*t20
        t286 = t285*t41
        t287 = q[900 + lane]*t214
        t288 = t230*t254
        t289 = P[0]*t268
        t290 = q[300 + lane]*t56
        t291 = q[300 + lane]*t40
        t292 = 2.0*t33*t45
        t293 = t12*t292
        t294 = t156*t270
        t295 = q[300 + lane]*t35
        t296 = q[300 + lane]*t61
        t297 = -t140 - t247
        t298 = t50*t91
        t299 = t297*t41
        t300 = t145*t93
        t301 = t147*t94
        t302 = t154*t88
        t303 = t153*t88
        t304 = t191*t303
        t305 = t161*t91
        t306 = t34*t86
        t307 = t34*t83
        t308 = -12.0*t221 + 6.0*t23
        t309 = t308*t41
        t310 = P[3]*t193
        t311 = P[3]*t83
        t312 = t64*t92
        t313 = t64*t86
        t314 = t161*t92
        t315 = t202*t303
        t316 = ((1.0/2.0))*t194
        t317 = ((1.0/2.0))*t193
        t318 = ((1.0/2.0))*t195
        t319 = ((1.0/2.0))*t92
        t320 = 6.0*t20 - 12.0*t21
        t321 = t320*t41
        t322 = t28*t311
        t323 = t216*t303
        t324 = t197 + t277
        t325 = t324*t41
        t326 = t230*t303
        t327 = P[0]*t317
        t328 = t156*t319
        t329 = t95 + t97
        t330 = 6.0*t1
        t331 = 6.0*t2
        t332 = -t330 - t331
        t333 = t104*t50
        t334 = t332*t41
        t335 = t106*t145
        t336 = t107*t147
        t337 = t102*t154
        t338 = t102*t153
        t339 = t202*t338
        t340 = t104*t161
        t341 = P[2]*q[0 + lane]
        t342 = q[100 + lane]*t341
        t343 = q[300 + lane]*t96
        t344 = t101*t34
        t345 = t34*t99
        t346 = P[3]*t204
        t347 = t105*t64
        t348 = P[3]*t99
        t349 = t101*t64
        t350 = t105*t161
        t351 = t216*t338
        t352 = ((1.0/2.0))*t205
        t353 = ((1.0/2.0))*t204
        t354 = ((1.0/2.0))*t206
        t355 = ((1.0/2.0))*t105
        t356 = q[0 + lane]*t181
        t357 = q[100 + lane]*t356
        t358 = 6.0*t186
        t359 = q[0 + lane]*t358
        t360 = q[200 + lane]*t341
        t361 = t230*t338
        t362 = q[200 + lane]*t356
        t363 = P[0]*t353
        t364 = q[200 + lane]*t56
        t365 = q[200 + lane]*t40
        t366 = q[100 + lane]*t56
        t367 = q[100 + lane]*t40
        t368 = q[200 + lane]*t214
        t369 = q[100 + lane]*t214
        t370 = t156*t355
        t371 = q[200 + lane]*t35
        t372 = q[200 + lane]*t61
        t373 = q[100 + lane]*t35
        t374 = q[100 + lane]*t61
        t375 = 6.0*t0
        t376 = -t331 - t375
        t377 = t117*t50
        t378 = t376*t41
        t379 = t119*t145
        t380 = t120*t147
        t381 = t114*t154
        t382 = t114*t153
        t383 = t216*t382
        t384 = t118*t161
        t385 = P[2]*t258
        t386 = t110*t34
        t387 = t113*t34
        t388 = P[3]*t232
        t389 = t128*t64
        t390 = P[3]*t218
        t391 = t118*t64
        t392 = t128*t161
        t393 = t230*t382
        t394 = ((1.0/2.0))*t218
        t395 = ((1.0/2.0))*t232
        t396 = ((1.0/2.0))*t118
        t397 = ((1.0/2.0))*t128
        t398 = t181*t258
        t399 = P[0]*t394
        t400 = q[0 + lane]*t56
        t401 = q[0 + lane]*t40
        t402 = t292*t341
        t403 = t156*t396
        t404 = q[0 + lane]*t35
        t405 = q[0 + lane]*t61
        t406 = -t330 - t375
        t407 = t127*t50
        t408 = t406*t41
        t409 = t129*t145
        t410 = t130*t147
        t411 = t125*t230
        t412 = t153*t411
        t413 = t122*t34
        t414 = P[0]*t395
        t415 = t124*t34
        t416 = t156*t397
        t417 = t133*t145
        t418 = t22*t34
        t419 = t24*t418
        t420 = t27*t418
        t421 = t135*t145
        t422 = t24*t27*t34
        t423 = t138*t27
        t424 = t133*t50
        t425 = t135*t50
        t426 = t133*t147
        t427 = t135*t147
        g[0 + lane] = t17*(q[0 + lane]*t11 + q[0 + lane]*t5 + t12*t16) + t19*t35 + t38*t40 + t44*t47 + t49*t51 + t52*t53 + t52*t58 + t54*t57 + t59*t62 + t63*t64
        g[100 + lane] = t17*(q[100 + lane]*t11 + q[100 + lane]*t5 + q[400 + lane]*t65) + t35*t68 + t40*t70 + t51*t75 + t57*t78 + t62*t80 + t72*t73 + t76*t77 + t76*t79 + t76*t81
        g[200 + lane] = t17*(q[200 + lane]*t11 + q[200 + lane]*t5 + q[500 + lane]*t65) + t35*t83 + t40*t86 + t51*t91 + t57*t93 + t62*t94 + t73*t88 + t77*t92 + t79*t92 + t81*t92
        g[300 + lane] = t101*t40 + t102*t73 + t104*t51 + t105*t77 + t105*t79 + t105*t81 + t106*t57 + t107*t62 + t17*(q[0 + lane]*t65 + q[300 + lane]*t95 + q[300 + lane]*t97) + t35*t99
        g[400 + lane] = t110*t35 + t113*t40 + t114*t73 + t117*t51 + t118*t77 + t118*t79 + t118*t81 + t119*t57 + t120*t62 + t17*(q[100 + lane]*t65 + q[400 + lane]*t95 + q[400 + lane]*t97)
        g[500 + lane] = t122*t35 + t124*t40 + t125*t73 + t127*t51 + t128*t77 + t128*t79 + t128*t81 + t129*t57 + t130*t62 + t17*(q[200 + lane]*t65 + q[500 + lane]*t95 + q[500 + lane]*t97)
        g[600 + lane] = t133*t57 + t22*t40
        g[700 + lane] = t135*t57 + t24*t40
        g[800 + lane] = t138*t57 + t27*t40
        g[900 + lane] = t133*t51
        g[1000 + lane] = t135*t51
        g[1100 + lane] = t138*t51
        g[1200 + lane] = t133*t62 + t22*t35
        g[1300 + lane] = t135*t62 + t24*t35
        g[1400 + lane] = t138*t62 + t27*t35
        H[0 + lane] = t10*t19*t63 + t142*t73 + t143*(q[1100 + lane]*q[400 + lane] - t48) + t144*t77 + t144*t79 + t144*t81 + t146*t38 + t148*t19 + t149*t19*t38 + t150*t63 + t152*t155 + t157*t44 + t159*t77 + t159*t79 + t159*t81 + t160*t38*t44 + 2.0*t162*t49 + t17*(P[2]*t6 + t0*t4 + t139)
        H[4 + lane] = H[60 + lane] = 6.0*q[400 + lane]*t187 + t143*t167 + t146*t70 + t148*t68 + t155*t173 + t162*t75 + t163*t185 + t165*t68 + t166*t70 + t168*t68 + t169*t170 + t169*t178 + t17*(q[100 + lane]*t164 + t163) + t171*t76 + t172*t70 + t174*t76 + t175*t77 + t175*t79 + t175*t81 + t176*t177 + t179*t52 + t180*t76 + t183*t53 + t183*t58
        H[8 + lane] = H[120 + lane] = t12*t184*t71 + t143*t188 + t146*t86 + t148*t83 + t155*t191 + t162*t91 + t165*t83 + t166*t86 + t168*t83 + t17*(q[200 + lane]*t164 + q[500 + lane]*t12) + t171*t92 + t172*t86 + t174*t92 + t177*t194 + t178*t193 + t180*t92 + t187*t71 + t189*t92 + t192*t77 + t192*t79 + t192*t81 + t195*t52 + t196*t53 + t196*t58
        H[12 + lane] = H[180 + lane] = t101*t146 + t101*t166 + t101*t172 + t104*t162 + t105*t171 + t105*t174 + t105*t180 + t105*t189 + t143*t200 + t148*t99 + t155*t202 + t165*t99 + t168*t99 + t17*(P[2]*t13 + t10*t13 + t65) + t177*t205 + t178*t204 + t199*t73 + t201*t77 + t201*t79 + t201*t81 + t203*t77 + t203*t79 + t203*t81 + t206*t52
        H[16 + lane] = H[240 + lane] = t110*t148 + t110*t165 + t110*t168 + t113*t146 + t113*t166 + t113*t172 + t117*t162 + t118*t171 + t118*t174 + t118*t180 + t118*t189 + t143*t212 + t155*t216 + t17*(P[3]*t137 + P[2]*t26) + t177*t219 + t178*t218 + t207 + t208 + t209 + t210 + t211*t73 + t213*t77 + t213*t79 + t213*t81 + t215 + t217*t77 + t217*t79 + t217*t81 + t220*t52
        H[20 + lane] = H[300 + lane] = t122*t148 + t122*t165 + t122*t168 + t124*t146 + t124*t166 + t124*t172 + t127*t162 + t128*t171 + t128*t174 + t128*t180 + t128*t189 + t143*t223 + t155*t230 + t17*(P[3]*t134 + P[2]*t221) + t177*t233 + t178*t232 + t222*t73 + t224*t77 + t224*t79 + t224*t81 - t225 - t226 - t227 - t228 - t229 + t231*t77 + t231*t79 + t231*t81 + t234*t52
        H[24 + lane] = H[360 + lane] = t133*t235 + t146*t22 + t166*t22 + t172*t22
        H[28 + lane] = H[420 + lane] = t135*t235 + t146*t24 + t166*t24 + t172*t24 - t236 - t237
        H[32 + lane] = H[480 + lane] = t138*t235 + t146*t27 + t166*t27 + t172*t27 + t238 + t239
        H[36 + lane] = H[540 + lane] = t133*t162 + t143*t22
        H[40 + lane] = H[600 + lane] = t135*t162 + t143*t24 - t240
        H[44 + lane] = H[660 + lane] = t138*t162 + t143*t27 + t241
        H[48 + lane] = H[720 + lane] = t133*t242 + t148*t22 + t165*t22 + t168*t22
        H[52 + lane] = H[780 + lane] = t135*t242 + t148*t24 + t165*t24 + t168*t24 - t243 - t244
        H[56 + lane] = H[840 + lane] = t138*t242 + t148*t27 + t165*t27 + t168*t27 + t245 + t246
        H[64 + lane] = t10*t169*t68 + t149*t68*t70 + t160*t70*t76 + t167*t249 + t169*t176 + t17*(P[2]*t7 + t1*t4 + t139) + t173*t253 + t179*t76 + t248*t73 + t250*t77 + t250*t79 + t250*t81 + t251*t70 + t252*t68 + t255*t77 + t255*t79 + t255*t81 + 2.0*t256*t76
        H[68 + lane] = H[124 + lane] = t17*(P[2]*t257 + t258*t4) + t186*t272 + t188*t249 + t191*t253 + t193*t261 + t193*t267 + t194*t268 + t195*t270 + t251*t86 + t252*t83 + t256*t92 + t259*t86 + t260*t83 + t262*t83 + t263*t86 + t264*t92 + t265*t91 + t266*t77 + t266*t79 + t266*t81 + t269*t92 + t271*t53 + t271*t58 + t272*t73
        H[72 + lane] = H[184 + lane] = t101*t251 + t101*t259 + t101*t263 + t104*t265 + t105*t256 + t105*t264 + t105*t269 + t105*t275 + t17*(P[3]*t136 + P[2]*t25) + t200*t249 + t202*t253 + t204*t267 + t205*t268 + t206*t270 - t207 - t208 - t209 - t210 - t215 + t252*t99 + t260*t99 + t262*t99 + t273*t73 + t274*t77 + t274*t79 + t274*t81 + t276*t77 + t276*t79 + t276*t81
        H[76 + lane] = H[244 + lane] = t110*t252 + t110*t260 + t110*t262 + t113*t251 + t113*t259 + t113*t263 + t117*t265 + t118*t256 + t118*t264 + t118*t269 + t118*t275 + t17*(P[2]*t14 + t10*t14 + t65) + t212*t249 + t216*t253 + t218*t267 + t219*t268 + t220*t270 + t278*t73 + t279*t77 + t279*t79 + t279*t81 + t280*t77 + t280*t79 + t280*t81
        H[80 + lane] = H[304 + lane] = t122*t252 + t122*t260 + t122*t262 + t124*t251 + t124*t259 + t124*t263 + t127*t265 + t128*t256 + t128*t264 + t128*t269 + t128*t275 + t17*(P[3]*t132 + P[2]*t21) + t223*t249 + t230*t253 + t232*t267 + t233*t268 + t234*t270 + t281 + t282 + t283 + t284 + t285*t73 + t286*t77 + t286*t79 + t286*t81 + t287 + t288*t77 + t288*t79 + t288*t81
        H[84 + lane] = H[364 + lane] = t133*t289 + t22*t251 + t22*t259 + t22*t263 + t236 + t237
        H[88 + lane] = H[424 + lane] = t135*t289 + t24*t251 + t24*t259 + t24*t263
        H[92 + lane] = H[484 + lane] = t138*t289 + t251*t27 + t259*t27 + t263*t27 - t290 - t291
        H[96 + lane] = H[544 + lane] = t133*t265 + t22*t249 + t240
        H[100 + lane] = H[604 + lane] = t135*t265 + t24*t249
        H[104 + lane] = H[664 + lane] = t138*t265 + t249*t27 - t293
        H[108 + lane] = H[724 + lane] = t133*t294 + t22*t252 + t22*t260 + t22*t262 + t243 + t244
        H[112 + lane] = H[784 + lane] = t135*t294 + t24*t252 + t24*t260 + t24*t262
        H[116 + lane] = H[844 + lane] = t138*t294 + t252*t27 + t260*t27 + t262*t27 - t295 - t296
        H[128 + lane] = t10*t193*t83 + t149*t83*t86 + t160*t86*t92 + t17*(P[2]*t8 + t139 + t2*t4) + t188*t298 + t191*t302 + t193*t194 + t195*t92 + t297*t73 + t299*t77 + t299*t79 + t299*t81 + t300*t86 + t301*t83 + t304*t77 + t304*t79 + t304*t81 + 2.0*t305*t92
        H[132 + lane] = H[188 + lane] = t101*t300 + t101*t307 + t101*t312 + t104*t314 + t105*t305 + t105*t313 + t105*t318 + t17*(2.0*P[3]*t221 + P[2]*t23) + t200*t298 + t202*t302 + t204*t311 + t204*t316 + t205*t317 + t206*t319 + t225 + t226 + t227 + t228 + t229 + t301*t99 + t306*t99 + t308*t73 + t309*t77 + t309*t79 + t309*t81 + t310*t99 + t315*t77 + t315*t79 + t315*t81
        H[136 + lane] = H[248 + lane] = t110*t301 + t110*t306 + t110*t310 + t113*t300 + t113*t307 + t113*t312 + t117*t314 + t118*t305 + t118*t313 + t118*t318 + t118*t322 + t17*(P[3]*t131 + P[2]*t20) + t212*t298 + t216*t302 + t218*t316 + t219*t317 + t220*t319 - t281 - t282 - t283 - t284 - t287 + t320*t73 + t321*t77 + t321*t79 + t321*t81 + t323*t77 + t323*t79 + t323*t81
        H[140 + lane] = H[308 + lane] = t122*t301 + t122*t306 + t122*t310 + t124*t300 + t124*t307 + t124*t312 + t127*t314 + t128*t305 + t128*t313 + t128*t318 + t128*t322 + t17*(P[2]*t15 + t10*t15 + t65) + t223*t298 + t230*t302 + t232*t316 + t233*t317 + t234*t319 + t324*t73 + t325*t77 + t325*t79 + t325*t81 + t326*t77 + t326*t79 + t326*t81
        H[144 + lane] = H[368 + lane] = t133*t327 + t22*t300 + t22*t307 + t22*t312 - t238 - t239
        H[148 + lane] = H[428 + lane] = t135*t327 + t24*t300 + t24*t307 + t24*t312 + t290 + t291
        H[152 + lane] = H[488 + lane] = t138*t327 + t27*t300 + t27*t307 + t27*t312
        H[156 + lane] = H[548 + lane] = t133*t314 + t22*t298 - t241
        H[160 + lane] = H[608 + lane] = t135*t314 + t24*t298 + t293
        H[164 + lane] = H[668 + lane] = t138*t314 + t27*t298
        H[168 + lane] = H[728 + lane] = t133*t328 + t22*t301 + t22*t306 + t22*t310 - t245 - t246
        H[172 + lane] = H[788 + lane] = t135*t328 + t24*t301 + t24*t306 + t24*t310 + t295 + t296
        H[176 + lane] = H[848 + lane] = t138*t328 + t27*t301 + t27*t306 + t27*t310
        H[192 + lane] = t10*t204*t99 + t101*t105*t160 + t101*t149*t99 + t101*t335 + t105*t206 + 2.0*t105*t340 + t17*(P[2]*t0 + t329 + t6*t96) + t200*t333 + t202*t337 + t204*t205 + t332*t73 + t334*t77 + t334*t79 + t334*t81 + t336*t99 + t339*t77 + t339*t79 + t339*t81
        H[196 + lane] = H[252 + lane] = q[100 + lane]*t359 + t110*t336 + t110*t344 + t110*t346 + t113*t335 + t113*t345 + t113*t347 + t117*t350 + t118*t340 + t118*t349 + t118*t354 + t17*(q[400 + lane]*t343 + t342) + t185*t342 + t212*t333 + t216*t337 + t218*t348 + t218*t352 + t219*t353 + t220*t355 + t351*t77 + t351*t79 + t351*t81 + t357*t53 + t357*t58
        H[200 + lane] = H[312 + lane] = q[200 + lane]*t359 + t122*t336 + t122*t344 + t122*t346 + t124*t335 + t124*t345 + t124*t347 + t127*t350 + t128*t340 + t128*t349 + t128*t354 + t17*(q[500 + lane]*t343 + t360) + t185*t360 + t223*t333 + t230*t337 + t232*t348 + t232*t352 + t233*t353 + t234*t355 + t361*t77 + t361*t79 + t361*t81 + t362*t53 + t362*t58
        H[204 + lane] = H[372 + lane] = t133*t363 + t22*t335 + t22*t345 + t22*t347
        H[208 + lane] = H[432 + lane] = t135*t363 + t24*t335 + t24*t345 + t24*t347 + t364 + t365
        H[212 + lane] = H[492 + lane] = t138*t363 + t27*t335 + t27*t345 + t27*t347 - t366 - t367
        H[216 + lane] = H[552 + lane] = t133*t350 + t22*t333
        H[220 + lane] = H[612 + lane] = t135*t350 + t24*t333 + t368
        H[224 + lane] = H[672 + lane] = t138*t350 + t27*t333 - t369
        H[228 + lane] = H[732 + lane] = t133*t370 + t22*t336 + t22*t344 + t22*t346
        H[232 + lane] = H[792 + lane] = t135*t370 + t24*t336 + t24*t344 + t24*t346 + t371 + t372
        H[236 + lane] = H[852 + lane] = t138*t370 + t27*t336 + t27*t344 + t27*t346 - t373 - t374
        H[256 + lane] = t10*t110*t218 + t110*t113*t149 + t110*t380 + t113*t118*t160 + t113*t379 + 2.0*t117*t384 + t118*t220 + t17*(P[2]*t1 + t329 + t7*t96) + t212*t377 + t216*t381 + t218*t219 + t376*t73 + t378*t77 + t378*t79 + t378*t81 + t383*t77 + t383*t79 + t383*t81
        H[260 + lane] = H[316 + lane] = t110*t388 + t113*t389 + t117*t392 + t122*t380 + t122*t387 + t122*t390 + t124*t379 + t124*t386 + t124*t391 + t127*t384 + t17*(t257*t96 + t385) + t185*t385 + t219*t395 + t220*t397 + t223*t377 + t230*t381 + t233*t394 + t234*t396 + t258*t358 + t393*t77 + t393*t79 + t393*t81 + t398*t53 + t398*t58
        H[264 + lane] = H[376 + lane] = t133*t399 + t22*t379 + t22*t386 + t22*t391 - t364 - t365
        H[268 + lane] = H[436 + lane] = t135*t399 + t24*t379 + t24*t386 + t24*t391
        H[272 + lane] = H[496 + lane] = t138*t399 + t27*t379 + t27*t386 + t27*t391 + t400 + t401
        H[276 + lane] = H[556 + lane] = t133*t384 + t22*t377 - t368
        H[280 + lane] = H[616 + lane] = t135*t384 + t24*t377
        H[284 + lane] = H[676 + lane] = t138*t384 + t27*t377 + t402
        H[288 + lane] = H[736 + lane] = t133*t403 + t22*t380 + t22*t387 + t22*t390 - t371 - t372
        H[292 + lane] = H[796 + lane] = t135*t403 + t24*t380 + t24*t387 + t24*t390
        H[296 + lane] = H[856 + lane] = t138*t403 + t27*t380 + t27*t387 + t27*t390 + t404 + t405
        H[320 + lane] = t10*t122*t232 + t122*t124*t149 + t122*t410 + t124*t128*t160 + t124*t409 + 2.0*t127*t392 + t128*t234 + t154*t411 + t17*(P[2]*t2 + t329 + t8*t96) + t223*t407 + t232*t233 + t406*t73 + t408*t77 + t408*t79 + t408*t81 + t412*t77 + t412*t79 + t412*t81
        H[324 + lane] = H[380 + lane] = t133*t414 + t22*t389 + t22*t409 + t22*t413 + t366 + t367
        H[328 + lane] = H[440 + lane] = t135*t414 + t24*t389 + t24*t409 + t24*t413 - t400 - t401
        H[332 + lane] = H[500 + lane] = t138*t414 + t27*t389 + t27*t409 + t27*t413
        H[336 + lane] = H[560 + lane] = t133*t392 + t22*t407 + t369
        H[340 + lane] = H[620 + lane] = t135*t392 + t24*t407 - t402
        H[344 + lane] = H[680 + lane] = t138*t392 + t27*t407
        H[348 + lane] = H[740 + lane] = t133*t416 + t22*t388 + t22*t410 + t22*t415 + t373 + t374
        H[352 + lane] = H[800 + lane] = t135*t416 + t24*t388 + t24*t410 + t24*t415 - t404 - t405
        H[356 + lane] = H[860 + lane] = t138*t416 + t27*t388 + t27*t410 + t27*t415
        H[384 + lane] = t22*t417
        H[388 + lane] = H[444 + lane] = t24*t417
        H[392 + lane] = H[504 + lane] = t27*t417
        H[396 + lane] = H[564 + lane] = 0.0
        H[400 + lane] = H[624 + lane] = 0.0
        H[404 + lane] = H[684 + lane] = 0.0
        H[408 + lane] = H[744 + lane] = t30*t34
        H[412 + lane] = H[804 + lane] = t419
        H[416 + lane] = H[864 + lane] = t420
        H[448 + lane] = t24*t421
        H[452 + lane] = H[508 + lane] = t27*t421
        H[456 + lane] = H[568 + lane] = 0.0
        H[460 + lane] = H[628 + lane] = 0.0
        H[464 + lane] = H[688 + lane] = 0.0
        H[468 + lane] = H[748 + lane] = t419
        H[472 + lane] = H[808 + lane] = t31*t34
        H[476 + lane] = H[868 + lane] = t422
        H[512 + lane] = t145*t423
        H[516 + lane] = H[572 + lane] = 0.0
        H[520 + lane] = H[632 + lane] = 0.0
        H[524 + lane] = H[692 + lane] = 0.0
        H[528 + lane] = H[752 + lane] = t420
        H[532 + lane] = H[812 + lane] = t422
        H[536 + lane] = H[872 + lane] = t29*t34
        H[576 + lane] = t22*t424
        H[580 + lane] = H[636 + lane] = t24*t424
        H[584 + lane] = H[696 + lane] = t27*t424
        H[588 + lane] = H[756 + lane] = 0.0
        H[592 + lane] = H[816 + lane] = 0.0
        H[596 + lane] = H[876 + lane] = 0.0
        H[640 + lane] = t24*t425
        H[644 + lane] = H[700 + lane] = t27*t425
        H[648 + lane] = H[760 + lane] = 0.0
        H[652 + lane] = H[820 + lane] = 0.0
        H[656 + lane] = H[880 + lane] = 0.0
        H[704 + lane] = t423*t50
        H[708 + lane] = H[764 + lane] = 0.0
        H[712 + lane] = H[824 + lane] = 0.0
        H[716 + lane] = H[884 + lane] = 0.0
        H[768 + lane] = t22*t426
        H[772 + lane] = H[828 + lane] = t24*t426
        H[776 + lane] = H[888 + lane] = t27*t426
        H[832 + lane] = t24*t427
        H[836 + lane] = H[892 + lane] = t27*t427
        H[896 + lane] = t147*t423

cdef inline void _strain_curvature(const double* q, double* out) noexcept nogil:
    # (ε11, ε22, ε12, κ11, κ22, κ12); 64 operations after CSE
    cdef double t0 = q[0]*q[4] - q[1]*q[3]
    cdef double t1 = q[1]*q[5] - q[2]*q[4]
    cdef double t2 = -q[0]*q[5] + q[2]*q[3]
    cdef double t3 = 1.0/((((t0*t0) + (t1*t1) + (t2*t2))*sqrt((t0*t0) + (t1*t1) + (t2*t2))))
    out[0] = ((1.0/2.0))*(q[0]*q[0]) + ((1.0/2.0))*(q[1]*q[1]) + ((1.0/2.0))*(q[2]*q[2]) + (-1.0/2.0)
    out[1] = ((1.0/2.0))*(q[3]*q[3]) + ((1.0/2.0))*(q[4]*q[4]) + ((1.0/2.0))*(q[5]*q[5]) + (-1.0/2.0)
    out[2] = ((1.0/2.0))*q[0]*q[3] + ((1.0/2.0))*q[1]*q[4] + ((1.0/2.0))*q[2]*q[5]
    out[3] = t3*(q[6]*t1 + q[7]*t2 + q[8]*t0)
    out[4] = t3*(q[12]*t1 + q[13]*t2 + q[14]*t0)
    out[5] = t3*(q[10]*t2 + q[11]*t0 + q[9]*t1)

cdef inline void _hermite(double p, double l, double* out) noexcept nogil:
    # s_k, s_k', s_k'' at p (12, order-major); 53 operations after CSE
    cdef double t0 = 1.0/((l*l))
    cdef double t1 = (p*p)
    cdef double t2 = 3.0*t0*t1
    cdef double t3 = -t2
    cdef double t4 = 1.0/((l*l*l))
    cdef double t5 = (p*p*p)
    cdef double t6 = 2.0*t4*t5
    cdef double t7 = 1.0/(l)
    cdef double t8 = t1*t7
    cdef double t9 = 6.0*t0
    cdef double t10 = p*t9
    cdef double t11 = -6.0*t1*t4 + t10
    cdef double t12 = 4.0*t7
    cdef double t13 = 2.0*t7
    cdef double t14 = -12.0*p*t4 + t9
    cdef double t15 = -t10
    out[0] = t3 + t6 + 1.0
    out[1] = p + t0*t5 - 2.0*t8
    out[2] = t2 - t6
    out[3] = t0*t5 - t8
    out[4] = -t11
    out[5] = -p*t12 + t2 + 1.0
    out[6] = t11
    out[7] = -p*t13 - t3
    out[8] = -t14
    out[9] = -t12 - t15
    out[10] = t14
    out[11] = -t13 - t15

cdef inline void _rigidities(double E11, double E22, double G12, double nu12, double h, double* out) noexcept nogil:
    # (D11, D22, D12, D1122) of an orthotropic plate; 15 operations after CSE
    cdef double t0 = (h*h*h)
    cdef double t1 = t0/(12.0 - 12.0*E22*(nu12*nu12)/E11)
    cdef double t2 = E22*t1
    out[0] = E11*t1
    out[1] = t2
    out[2] = ((1.0/6.0))*G12*t0
    out[3] = nu12*t2

cdef inline void _mass16(double a, double b, double mu, double* M) noexcept nogil:
    # μ M̂_a ⊗ M̂_b (16×16); M = this ⊗ I3; 70 operations after CSE
    cdef double t0 = a*mu
    cdef double t1 = b*t0
    cdef double t2 = ((169.0/1225.0))*t1
    cdef double t3 = (b*b)
    cdef double t4 = t0*t3
    cdef double t5 = ((143.0/7350.0))*t4
    cdef double t6 = ((117.0/2450.0))*t1
    cdef double t7 = ((169.0/14700.0))*t4
    cdef double t8 = -t7
    cdef double t9 = (a*a)*mu
    cdef double t10 = b*t9
    cdef double t11 = ((143.0/7350.0))*t10
    cdef double t12 = t3*t9
    cdef double t13 = ((121.0/44100.0))*t12
    cdef double t14 = ((33.0/4900.0))*t10
    cdef double t15 = ((143.0/88200.0))*t12
    cdef double t16 = -t15
    cdef double t17 = ((33.0/4900.0))*t4
    cdef double t18 = ((81.0/4900.0))*t1
    cdef double t19 = ((39.0/9800.0))*t4
    cdef double t20 = -t19
    cdef double t21 = ((169.0/14700.0))*t10
    cdef double t22 = -t21
    cdef double t23 = ((39.0/9800.0))*t10
    cdef double t24 = -t23
    cdef double t25 = ((169.0/176400.0))*t12
    cdef double t26 = (b*b*b)
    cdef double t27 = t0*t26
    cdef double t28 = ((13.0/3675.0))*t27
    cdef double t29 = -(13.0/4900.0)*t27
    cdef double t30 = t26*t9
    cdef double t31 = ((11.0/22050.0))*t30
    cdef double t32 = ((11.0/29400.0))*t30
    cdef double t33 = -t32
    cdef double t34 = ((3.0/2450.0))*t27
    cdef double t35 = -(9.0/9800.0)*t27
    cdef double t36 = ((13.0/44100.0))*t30
    cdef double t37 = -t36
    cdef double t38 = -t25
    cdef double t39 = ((13.0/58800.0))*t30
    cdef double t40 = -t5
    cdef double t41 = -t13
    cdef double t42 = -t17
    cdef double t43 = (a*a*a)*mu
    cdef double t44 = b*t43
    cdef double t45 = ((13.0/3675.0))*t44
    cdef double t46 = t3*t43
    cdef double t47 = ((11.0/22050.0))*t46
    cdef double t48 = ((3.0/2450.0))*t44
    cdef double t49 = ((13.0/44100.0))*t46
    cdef double t50 = -t49
    cdef double t51 = -(13.0/4900.0)*t44
    cdef double t52 = ((11.0/29400.0))*t46
    cdef double t53 = -t52
    cdef double t54 = -(9.0/9800.0)*t44
    cdef double t55 = ((13.0/58800.0))*t46
    cdef double t56 = t26*t43
    cdef double t57 = ((1.0/11025.0))*t56
    cdef double t58 = -(1.0/14700.0)*t56
    cdef double t59 = -t39
    cdef double t60 = -t55
    cdef double t61 = ((1.0/19600.0))*t56
    cdef double t62 = -t47
    cdef double t63 = -t11
    cdef double t64 = -t14
    cdef double t65 = -t31
    M[0] = t2
    M[1] = M[16] = t5
    M[2] = M[32] = t6
    M[3] = M[48] = t8
    M[4] = M[64] = t11
    M[5] = M[80] = t13
    M[6] = M[96] = t14
    M[7] = M[112] = t16
    M[8] = M[128] = t6
    M[9] = M[144] = t17
    M[10] = M[160] = t18
    M[11] = M[176] = t20
    M[12] = M[192] = t22
    M[13] = M[208] = t16
    M[14] = M[224] = t24
    M[15] = M[240] = t25
    M[17] = t28
    M[18] = M[33] = t7
    M[19] = M[49] = t29
    M[20] = M[65] = t13
    M[21] = M[81] = t31
    M[22] = M[97] = t15
    M[23] = M[113] = t33
    M[24] = M[129] = t17
    M[25] = M[145] = t34
    M[26] = M[161] = t19
    M[27] = M[177] = t35
    M[28] = M[193] = t16
    M[29] = M[209] = t37
    M[30] = M[225] = t38
    M[31] = M[241] = t39
    M[34] = t2
    M[35] = M[50] = t40
    M[36] = M[66] = t14
    M[37] = M[82] = t15
    M[38] = M[98] = t11
    M[39] = M[114] = t41
    M[40] = M[130] = t18
    M[41] = M[146] = t19
    M[42] = M[162] = t6
    M[43] = M[178] = t42
    M[44] = M[194] = t24
    M[45] = M[210] = t38
    M[46] = M[226] = t22
    M[47] = M[242] = t15
    M[51] = t28
    M[52] = M[67] = t16
    M[53] = M[83] = t33
    M[54] = M[99] = t41
    M[55] = M[115] = t31
    M[56] = M[131] = t20
    M[57] = M[147] = t35
    M[58] = M[163] = t42
    M[59] = M[179] = t34
    M[60] = M[195] = t25
    M[61] = M[211] = t39
    M[62] = M[227] = t15
    M[63] = M[243] = t37
    M[68] = t45
    M[69] = M[84] = t47
    M[70] = M[100] = t48
    M[71] = M[116] = t50
    M[72] = M[132] = t21
    M[73] = M[148] = t15
    M[74] = M[164] = t23
    M[75] = M[180] = t38
    M[76] = M[196] = t51
    M[77] = M[212] = t53
    M[78] = M[228] = t54
    M[79] = M[244] = t55
    M[85] = t57
    M[86] = M[101] = t49
    M[87] = M[117] = t58
    M[88] = M[133] = t15
    M[89] = M[149] = t36
    M[90] = M[165] = t25
    M[91] = M[181] = t59
    M[92] = M[197] = t53
    M[93] = M[213] = t58
    M[94] = M[229] = t60
    M[95] = M[245] = t61
    M[102] = t45
    M[103] = M[118] = t62
    M[104] = M[134] = t23
    M[105] = M[150] = t25
    M[106] = M[166] = t21
    M[107] = M[182] = t16
    M[108] = M[198] = t54
    M[109] = M[214] = t60
    M[110] = M[230] = t51
    M[111] = M[246] = t52
    M[119] = t57
    M[120] = M[135] = t38
    M[121] = M[151] = t59
    M[122] = M[167] = t16
    M[123] = M[183] = t36
    M[124] = M[199] = t55
    M[125] = M[215] = t61
    M[126] = M[231] = t52
    M[127] = M[247] = t58
    M[136] = t2
    M[137] = M[152] = t5
    M[138] = M[168] = t6
    M[139] = M[184] = t8
    M[140] = M[200] = t63
    M[141] = M[216] = t41
    M[142] = M[232] = t64
    M[143] = M[248] = t15
    M[153] = t28
    M[154] = M[169] = t7
    M[155] = M[185] = t29
    M[156] = M[201] = t41
    M[157] = M[217] = t65
    M[158] = M[233] = t16
    M[159] = M[249] = t32
    M[170] = t2
    M[171] = M[186] = t40
    M[172] = M[202] = t64
    M[173] = M[218] = t16
    M[174] = M[234] = t63
    M[175] = M[250] = t13
    M[187] = t28
    M[188] = M[203] = t15
    M[189] = M[219] = t32
    M[190] = M[235] = t13
    M[191] = M[251] = t65
    M[204] = t45
    M[205] = M[220] = t47
    M[206] = M[236] = t48
    M[207] = M[252] = t50
    M[221] = t57
    M[222] = M[237] = t49
    M[223] = M[253] = t58
    M[238] = t45
    M[239] = M[254] = t62
    M[255] = t57

cdef inline void _load16(double a, double b, double* out) noexcept nogil:
    # S̄ = ∫∫ S dP (16); Q_g = μ S̄ ⊗ g; 13 operations after CSE
    cdef double t0 = ((1.0/4.0))*a*b
    cdef double t1 = (b*b)
    cdef double t2 = ((1.0/24.0))*a*t1
    cdef double t3 = -t2
    cdef double t4 = (a*a)
    cdef double t5 = ((1.0/24.0))*b*t4
    cdef double t6 = ((1.0/144.0))*t1*t4
    cdef double t7 = -t6
    cdef double t8 = -t5
    out[0] = t0
    out[1] = t2
    out[2] = t0
    out[3] = t3
    out[4] = t5
    out[5] = t6
    out[6] = t5
    out[7] = t7
    out[8] = t0
    out[9] = t2
    out[10] = t0
    out[11] = t3
    out[12] = t8
    out[13] = t7
    out[14] = t8
    out[15] = t6


cdef void _element_any(const double* e, const double* A, const double* wA, int n1,
                       const double* B, const double* wB, int n2, const double* P, int mode,
                       double* U, double* Q, double* K) noexcept nogil:
    # One element. A[o][g][i] = d^o s_i/dp1^o at point g (B likewise along p2); w are the
    # Gauss weights times the Jacobian. mode 0: energy U; 1: force Q; 2: Q and tangent K.
    # All points are held as rows [slot][point] of 100 (point = g1·n2 + g2, padded
    # with the last point to whole batches of 4, weight 0), so that gathering q,
    # evaluating ∂W and scattering w ∂W are each one loop along a row, which the compiler
    # puts on vector lanes; the _lanes kernels take 4 points of these rows at a time.
    cdef double S[360]     # [o2][i][c][g2]: point forces contracted along p1
    cdef double Ax[1200]       # [o1][i][point]: A[o1][g1][i]
    cdef double Bx[1200]       # [o2][j][point]: B[o2][g2][j]
    cdef double Tx[3600]       # [o2][i][c][point]: Σ_j B[o2][g2][j] e[4i + j][c], e along p2
    cdef double qa[1500]       # [slot][point]: q
    cdef double ga[1500]       # [slot][point]: ∂W, then w ∂W
    cdef double Wa[100]
    cdef double wt[100]            # w at each point, 0 on the padding
    cdef double Px[100]            # one row of S before its sum along p1
    cdef int gi1[100]
    cdef int gi2[100]
    cdef double acc[12]
    cdef int npts = n1 * n2, npad, p0, pt, lane, r
    cdef double Hb[900]   # [slot][lane]: ∂²W at the points of a batch
    cdef double N[80]      # [d][k]: B = N ⊗ I3 at the current point
    cdef double HB[480]    # [d][pair][l], pairs (c, cc) with c <= cc
    cdef double Kl[1536]   # [k][pair][l]: tangent with the shape index l innermost
    cdef double w, s, e0, e1, e2, e3
    cdef double h0, h1, h2, h3, h4  # HB's values, shared by a block of rows k
    cdef int o, i, j, c, g1, g2, d, k, l, idx
    npad = (npts + 3) // 4 * 4
    pt = 0
    for g1 in range(n1):
        for g2 in range(n2):
            gi1[pt] = g1
            gi2[pt] = g2
            wt[pt] = wA[g1] * wB[g2]
            pt += 1
    for pt in range(npts, npad):
        gi1[pt] = n1 - 1
        gi2[pt] = n2 - 1
        wt[pt] = 0.0
    # (copied row by row, the padding from the last point: an index table would make the
    # compiler gather, which costs more)
    for o in range(3):
        for i in range(4):
            r = o * 4 + i
            for g1 in range(n1):
                s = A[(o * n1 + g1) * 4 + i]
                for g2 in range(n2):
                    Ax[r * 100 + g1 * n2 + g2] = s
                    Bx[r * 100 + g1 * n2 + g2] = B[(o * n2 + g2) * 4 + i]
            for pt in range(npts, npad):
                Ax[r * 100 + pt] = Ax[r * 100 + npts - 1]
                Bx[r * 100 + pt] = Bx[r * 100 + npts - 1]
    # e contracted along p2 at every point, a row at a time (contracted at the n2 points of a
    # side and then copied along p1, a fifth of the force's time went in scalar stores)
    for o in range(3):
        for i in range(4):
            for c in range(3):
                r = (o * 4 + i) * 3 + c
                e0 = e[(4 * i) * 3 + c]
                e1 = e[(4 * i + 1) * 3 + c]
                e2 = e[(4 * i + 2) * 3 + c]
                e3 = e[(4 * i + 3) * 3 + c]
                for pt in range(npad):
                    Tx[r * 100 + pt] = (Bx[400 * o + pt] * e0 + Bx[400 * o + 100 + pt] * e1
                                                 + Bx[400 * o + 200 + pt] * e2
                                                 + Bx[400 * o + 300 + pt] * e3)
    # q at all points: slot 3·v + c of local vector v = (o1, o2) is Σ_i A[o1][g1][i] Tx[o2][i][c][point].
    for c in range(3):
        for pt in range(npad):
            qa[(0 + c) * 100 + pt] = (Ax[400 + pt] * Tx[(0 + c) * 100 + pt] + Ax[500 + pt] * Tx[(3 + c) * 100 + pt] + Ax[600 + pt] * Tx[(6 + c) * 100 + pt] + Ax[700 + pt] * Tx[(9 + c) * 100 + pt])
        for pt in range(npad):
            qa[(3 + c) * 100 + pt] = (Ax[0 + pt] * Tx[(12 + c) * 100 + pt] + Ax[100 + pt] * Tx[(15 + c) * 100 + pt] + Ax[200 + pt] * Tx[(18 + c) * 100 + pt] + Ax[300 + pt] * Tx[(21 + c) * 100 + pt])
        for pt in range(npad):
            qa[(6 + c) * 100 + pt] = (Ax[800 + pt] * Tx[(0 + c) * 100 + pt] + Ax[900 + pt] * Tx[(3 + c) * 100 + pt] + Ax[1000 + pt] * Tx[(6 + c) * 100 + pt] + Ax[1100 + pt] * Tx[(9 + c) * 100 + pt])
        for pt in range(npad):
            qa[(9 + c) * 100 + pt] = (Ax[400 + pt] * Tx[(12 + c) * 100 + pt] + Ax[500 + pt] * Tx[(15 + c) * 100 + pt] + Ax[600 + pt] * Tx[(18 + c) * 100 + pt] + Ax[700 + pt] * Tx[(21 + c) * 100 + pt])
        for pt in range(npad):
            qa[(12 + c) * 100 + pt] = (Ax[0 + pt] * Tx[(24 + c) * 100 + pt] + Ax[100 + pt] * Tx[(27 + c) * 100 + pt] + Ax[200 + pt] * Tx[(30 + c) * 100 + pt] + Ax[300 + pt] * Tx[(33 + c) * 100 + pt])
    if mode == 0:
        for p0 in range(0, npad, 4):
            _energy_density_lanes(&qa[p0], P, &Wa[p0])
        s = 0.0
        for pt in range(npad):
            s = s + wt[pt] * Wa[pt]
        U[0] = s
        return
    if mode == 1:
        for p0 in range(0, npad, 4):
            _energy_gradient_lanes(&qa[p0], P, &ga[p0])
    else:
        memset(Kl, 0, sizeof(Kl))
        for p0 in range(0, npad, 4):
            _energy_hessian_lanes(&qa[p0], P, &ga[p0], Hb)
            for lane in range(min(4, npts - p0)):
                pt = p0 + lane
                g1 = gi1[pt]
                g2 = gi2[pt]
                w = wt[pt]
                for i in range(4):
                    for j in range(4):
                        N[0 + 4 * i + j] = A[(1 * n1 + g1) * 4 + i] * B[(0 * n2 + g2) * 4 + j]
                        N[16 + 4 * i + j] = A[(0 * n1 + g1) * 4 + i] * B[(1 * n2 + g2) * 4 + j]
                        N[32 + 4 * i + j] = A[(2 * n1 + g1) * 4 + i] * B[(0 * n2 + g2) * 4 + j]
                        N[48 + 4 * i + j] = A[(1 * n1 + g1) * 4 + i] * B[(1 * n2 + g2) * 4 + j]
                        N[64 + 4 * i + j] = A[(0 * n1 + g1) * 4 + i] * B[(2 * n2 + g2) * 4 + j]
                # HB[d][pair][l] = w Σ_dd H[(d, c), (dd, cc)] N[dd][l] over the component pairs
                # c <= cc only: the tangent is symmetric, so K_(c,cc) = K_(cc,c)ᵀ.
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 0) * 16 + l] = w * (Hb[((3 * d + 0) * 15 + 0) * 4 + lane] * N[0 + l] + Hb[((3 * d + 0) * 15 + 3) * 4 + lane] * N[16 + l] + Hb[((3 * d + 0) * 15 + 6) * 4 + lane] * N[32 + l] + Hb[((3 * d + 0) * 15 + 9) * 4 + lane] * N[48 + l] + Hb[((3 * d + 0) * 15 + 12) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 1) * 16 + l] = w * (Hb[((3 * d + 1) * 15 + 1) * 4 + lane] * N[0 + l] + Hb[((3 * d + 1) * 15 + 4) * 4 + lane] * N[16 + l] + Hb[((3 * d + 1) * 15 + 7) * 4 + lane] * N[32 + l] + Hb[((3 * d + 1) * 15 + 10) * 4 + lane] * N[48 + l] + Hb[((3 * d + 1) * 15 + 13) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 2) * 16 + l] = w * (Hb[((3 * d + 2) * 15 + 2) * 4 + lane] * N[0 + l] + Hb[((3 * d + 2) * 15 + 5) * 4 + lane] * N[16 + l] + Hb[((3 * d + 2) * 15 + 8) * 4 + lane] * N[32 + l] + Hb[((3 * d + 2) * 15 + 11) * 4 + lane] * N[48 + l] + Hb[((3 * d + 2) * 15 + 14) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 3) * 16 + l] = w * (Hb[((3 * d + 0) * 15 + 1) * 4 + lane] * N[0 + l] + Hb[((3 * d + 0) * 15 + 4) * 4 + lane] * N[16 + l] + Hb[((3 * d + 0) * 15 + 7) * 4 + lane] * N[32 + l] + Hb[((3 * d + 0) * 15 + 10) * 4 + lane] * N[48 + l] + Hb[((3 * d + 0) * 15 + 13) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 4) * 16 + l] = w * (Hb[((3 * d + 0) * 15 + 2) * 4 + lane] * N[0 + l] + Hb[((3 * d + 0) * 15 + 5) * 4 + lane] * N[16 + l] + Hb[((3 * d + 0) * 15 + 8) * 4 + lane] * N[32 + l] + Hb[((3 * d + 0) * 15 + 11) * 4 + lane] * N[48 + l] + Hb[((3 * d + 0) * 15 + 14) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 5) * 16 + l] = w * (Hb[((3 * d + 1) * 15 + 2) * 4 + lane] * N[0 + l] + Hb[((3 * d + 1) * 15 + 5) * 4 + lane] * N[16 + l] + Hb[((3 * d + 1) * 15 + 8) * 4 + lane] * N[32 + l] + Hb[((3 * d + 1) * 15 + 11) * 4 + lane] * N[48 + l] + Hb[((3 * d + 1) * 15 + 14) * 4 + lane] * N[64 + l])
                # Kl[k][pair][l] += Σ_d N[d][k] HB[d][pair][l], 4 rows k at a time: each HB
                # value loaded serves 4 rows (a row at a time, the loads and stores of
                # Kl and HB outnumbered the multiply-adds, and bounded the loop).
                for k in range(0, 16, 4):
                    for idx in range(96):
                        h0 = HB[0 + idx]
                        h1 = HB[96 + idx]
                        h2 = HB[192 + idx]
                        h3 = HB[288 + idx]
                        h4 = HB[384 + idx]
                        Kl[(k + 0) * 96 + idx] += N[0 + k] * h0 + N[16 + k] * h1 + N[32 + k] * h2 + N[48 + k] * h3 + N[64 + k] * h4
                        Kl[(k + 1) * 96 + idx] += N[1 + k] * h0 + N[17 + k] * h1 + N[33 + k] * h2 + N[49 + k] * h3 + N[65 + k] * h4
                        Kl[(k + 2) * 96 + idx] += N[2 + k] * h0 + N[18 + k] * h1 + N[34 + k] * h2 + N[50 + k] * h3 + N[66 + k] * h4
                        Kl[(k + 3) * 96 + idx] += N[3 + k] * h0 + N[19 + k] * h1 + N[35 + k] * h2 + N[51 + k] * h3 + N[67 + k] * h4

    # w ∂W scattered back: S[o2][i][c][g2] = Σ_g1 Σ_(o1, o2) A[o1][g1][i] w ∂W[slot], one row at a
    # time along the points, then summed along p1.
    for r in range(15):
        for pt in range(npad):
            ga[r * 100 + pt] *= wt[pt]
    for i in range(4):
        for c in range(3):
            for pt in range(npad):
                Px[pt] = Ax[(4 + i) * 100 + pt] * ga[(0 + c) * 100 + pt] + Ax[(8 + i) * 100 + pt] * ga[(6 + c) * 100 + pt]
            r = ((0 + i) * 3 + c) * 10
            for g2 in range(n2):
                S[r + g2] = Px[g2]
            for g1 in range(1, n1):      # (rows at a time: a sum down each column is a chain)
                for g2 in range(n2):
                    S[r + g2] += Px[g1 * n2 + g2]
    for i in range(4):
        for c in range(3):
            for pt in range(npad):
                Px[pt] = Ax[(0 + i) * 100 + pt] * ga[(3 + c) * 100 + pt] + Ax[(4 + i) * 100 + pt] * ga[(9 + c) * 100 + pt]
            r = ((4 + i) * 3 + c) * 10
            for g2 in range(n2):
                S[r + g2] = Px[g2]
            for g1 in range(1, n1):      # (rows at a time: a sum down each column is a chain)
                for g2 in range(n2):
                    S[r + g2] += Px[g1 * n2 + g2]
    for i in range(4):
        for c in range(3):
            for pt in range(npad):
                Px[pt] = Ax[(0 + i) * 100 + pt] * ga[(12 + c) * 100 + pt]
            r = ((8 + i) * 3 + c) * 10
            for g2 in range(n2):
                S[r + g2] = Px[g2]
            for g1 in range(1, n1):      # (rows at a time: a sum down each column is a chain)
                for g2 in range(n2):
                    S[r + g2] += Px[g1 * n2 + g2]
    # Q = Σ_o,g2 B ⊗ S along p2: the twelve sums of one i side by side (a single running sum
    # is a chain of dependent additions, which left this short loop a third of the force's time)
    for i in range(4):
        for j in range(12):
            acc[j] = 0.0
        for o in range(3):
            for g2 in range(n2):
                for j in range(4):
                    s = B[(o * n2 + g2) * 4 + j]
                    for c in range(3):
                        acc[3 * j + c] += s * S[((o * 4 + i) * 3 + c) * 10 + g2]
        for j in range(12):
            Q[12 * i + j] = acc[j]
    if mode == 2:
        for k in range(16):
            for l in range(16):
                K[(3 * k + 0) * 48 + 3 * l + 0] = Kl[k * 96 + 0 + l]
                K[(3 * k + 1) * 48 + 3 * l + 1] = Kl[k * 96 + 16 + l]
                K[(3 * k + 2) * 48 + 3 * l + 2] = Kl[k * 96 + 32 + l]
                K[(3 * k + 0) * 48 + 3 * l + 1] = Kl[k * 96 + 48 + l]
                K[(3 * k + 1) * 48 + 3 * l + 0] = Kl[l * 96 + 48 + k]
                K[(3 * k + 0) * 48 + 3 * l + 2] = Kl[k * 96 + 64 + l]
                K[(3 * k + 2) * 48 + 3 * l + 0] = Kl[l * 96 + 64 + k]
                K[(3 * k + 1) * 48 + 3 * l + 2] = Kl[k * 96 + 80 + l]
                K[(3 * k + 2) * 48 + 3 * l + 1] = Kl[l * 96 + 80 + k]


cdef void _element_5x5(const double* e, const double* A, const double* wA, const double* B,
                     const double* wB, const double* P, int mode, double* U, double* Q, double* K) noexcept nogil:
    # One element. A[o][g][i] = d^o s_i/dp1^o at point g (B likewise along p2); w are the
    # Gauss weights times the Jacobian. mode 0: energy U; 1: force Q; 2: Q and tangent K.
    # All points are held as rows [slot][point] of 100 (point = g1·n2 + g2, padded
    # with the last point to whole batches of 4, weight 0), so that gathering q,
    # evaluating ∂W and scattering w ∂W are each one loop along a row, which the compiler
    # puts on vector lanes; the _lanes kernels take 4 points of these rows at a time.
    cdef double S[360]     # [o2][i][c][g2]: point forces contracted along p1
    cdef double Ax[1200]       # [o1][i][point]: A[o1][g1][i]
    cdef double Bx[1200]       # [o2][j][point]: B[o2][g2][j]
    cdef double Tx[3600]       # [o2][i][c][point]: Σ_j B[o2][g2][j] e[4i + j][c], e along p2
    cdef double qa[1500]       # [slot][point]: q
    cdef double ga[1500]       # [slot][point]: ∂W, then w ∂W
    cdef double Wa[100]
    cdef double wt[100]            # w at each point, 0 on the padding
    cdef double Px[100]            # one row of S before its sum along p1
    cdef int gi1[100]
    cdef int gi2[100]
    cdef double acc[12]
    cdef int npts = 5 * 5, npad, p0, pt, lane, r
    cdef double Hb[900]   # [slot][lane]: ∂²W at the points of a batch
    cdef double N[80]      # [d][k]: B = N ⊗ I3 at the current point
    cdef double HB[480]    # [d][pair][l], pairs (c, cc) with c <= cc
    cdef double Kl[1536]   # [k][pair][l]: tangent with the shape index l innermost
    cdef double w, s, e0, e1, e2, e3
    cdef double h0, h1, h2, h3, h4  # HB's values, shared by a block of rows k
    cdef int o, i, j, c, g1, g2, d, k, l, idx
    npad = (npts + 3) // 4 * 4
    pt = 0
    for g1 in range(5):
        for g2 in range(5):
            gi1[pt] = g1
            gi2[pt] = g2
            wt[pt] = wA[g1] * wB[g2]
            pt += 1
    for pt in range(npts, npad):
        gi1[pt] = 5 - 1
        gi2[pt] = 5 - 1
        wt[pt] = 0.0
    # (copied row by row, the padding from the last point: an index table would make the
    # compiler gather, which costs more)
    for o in range(3):
        for i in range(4):
            r = o * 4 + i
            for g1 in range(5):
                s = A[(o * 5 + g1) * 4 + i]
                for g2 in range(5):
                    Ax[r * 100 + g1 * 5 + g2] = s
                    Bx[r * 100 + g1 * 5 + g2] = B[(o * 5 + g2) * 4 + i]
            for pt in range(npts, npad):
                Ax[r * 100 + pt] = Ax[r * 100 + npts - 1]
                Bx[r * 100 + pt] = Bx[r * 100 + npts - 1]
    # e contracted along p2 at every point, a row at a time (contracted at the n2 points of a
    # side and then copied along p1, a fifth of the force's time went in scalar stores)
    for o in range(3):
        for i in range(4):
            for c in range(3):
                r = (o * 4 + i) * 3 + c
                e0 = e[(4 * i) * 3 + c]
                e1 = e[(4 * i + 1) * 3 + c]
                e2 = e[(4 * i + 2) * 3 + c]
                e3 = e[(4 * i + 3) * 3 + c]
                for pt in range(npad):
                    Tx[r * 100 + pt] = (Bx[400 * o + pt] * e0 + Bx[400 * o + 100 + pt] * e1
                                                 + Bx[400 * o + 200 + pt] * e2
                                                 + Bx[400 * o + 300 + pt] * e3)
    # q at all points: slot 3·v + c of local vector v = (o1, o2) is Σ_i A[o1][g1][i] Tx[o2][i][c][point].
    for c in range(3):
        for pt in range(npad):
            qa[(0 + c) * 100 + pt] = (Ax[400 + pt] * Tx[(0 + c) * 100 + pt] + Ax[500 + pt] * Tx[(3 + c) * 100 + pt] + Ax[600 + pt] * Tx[(6 + c) * 100 + pt] + Ax[700 + pt] * Tx[(9 + c) * 100 + pt])
        for pt in range(npad):
            qa[(3 + c) * 100 + pt] = (Ax[0 + pt] * Tx[(12 + c) * 100 + pt] + Ax[100 + pt] * Tx[(15 + c) * 100 + pt] + Ax[200 + pt] * Tx[(18 + c) * 100 + pt] + Ax[300 + pt] * Tx[(21 + c) * 100 + pt])
        for pt in range(npad):
            qa[(6 + c) * 100 + pt] = (Ax[800 + pt] * Tx[(0 + c) * 100 + pt] + Ax[900 + pt] * Tx[(3 + c) * 100 + pt] + Ax[1000 + pt] * Tx[(6 + c) * 100 + pt] + Ax[1100 + pt] * Tx[(9 + c) * 100 + pt])
        for pt in range(npad):
            qa[(9 + c) * 100 + pt] = (Ax[400 + pt] * Tx[(12 + c) * 100 + pt] + Ax[500 + pt] * Tx[(15 + c) * 100 + pt] + Ax[600 + pt] * Tx[(18 + c) * 100 + pt] + Ax[700 + pt] * Tx[(21 + c) * 100 + pt])
        for pt in range(npad):
            qa[(12 + c) * 100 + pt] = (Ax[0 + pt] * Tx[(24 + c) * 100 + pt] + Ax[100 + pt] * Tx[(27 + c) * 100 + pt] + Ax[200 + pt] * Tx[(30 + c) * 100 + pt] + Ax[300 + pt] * Tx[(33 + c) * 100 + pt])
    if mode == 0:
        for p0 in range(0, npad, 4):
            _energy_density_lanes(&qa[p0], P, &Wa[p0])
        s = 0.0
        for pt in range(npad):
            s = s + wt[pt] * Wa[pt]
        U[0] = s
        return
    if mode == 1:
        for p0 in range(0, npad, 4):
            _energy_gradient_lanes(&qa[p0], P, &ga[p0])
    else:
        memset(Kl, 0, sizeof(Kl))
        for p0 in range(0, npad, 4):
            _energy_hessian_lanes(&qa[p0], P, &ga[p0], Hb)
            for lane in range(min(4, npts - p0)):
                pt = p0 + lane
                g1 = gi1[pt]
                g2 = gi2[pt]
                w = wt[pt]
                for i in range(4):
                    for j in range(4):
                        N[0 + 4 * i + j] = A[(1 * 5 + g1) * 4 + i] * B[(0 * 5 + g2) * 4 + j]
                        N[16 + 4 * i + j] = A[(0 * 5 + g1) * 4 + i] * B[(1 * 5 + g2) * 4 + j]
                        N[32 + 4 * i + j] = A[(2 * 5 + g1) * 4 + i] * B[(0 * 5 + g2) * 4 + j]
                        N[48 + 4 * i + j] = A[(1 * 5 + g1) * 4 + i] * B[(1 * 5 + g2) * 4 + j]
                        N[64 + 4 * i + j] = A[(0 * 5 + g1) * 4 + i] * B[(2 * 5 + g2) * 4 + j]
                # HB[d][pair][l] = w Σ_dd H[(d, c), (dd, cc)] N[dd][l] over the component pairs
                # c <= cc only: the tangent is symmetric, so K_(c,cc) = K_(cc,c)ᵀ.
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 0) * 16 + l] = w * (Hb[((3 * d + 0) * 15 + 0) * 4 + lane] * N[0 + l] + Hb[((3 * d + 0) * 15 + 3) * 4 + lane] * N[16 + l] + Hb[((3 * d + 0) * 15 + 6) * 4 + lane] * N[32 + l] + Hb[((3 * d + 0) * 15 + 9) * 4 + lane] * N[48 + l] + Hb[((3 * d + 0) * 15 + 12) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 1) * 16 + l] = w * (Hb[((3 * d + 1) * 15 + 1) * 4 + lane] * N[0 + l] + Hb[((3 * d + 1) * 15 + 4) * 4 + lane] * N[16 + l] + Hb[((3 * d + 1) * 15 + 7) * 4 + lane] * N[32 + l] + Hb[((3 * d + 1) * 15 + 10) * 4 + lane] * N[48 + l] + Hb[((3 * d + 1) * 15 + 13) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 2) * 16 + l] = w * (Hb[((3 * d + 2) * 15 + 2) * 4 + lane] * N[0 + l] + Hb[((3 * d + 2) * 15 + 5) * 4 + lane] * N[16 + l] + Hb[((3 * d + 2) * 15 + 8) * 4 + lane] * N[32 + l] + Hb[((3 * d + 2) * 15 + 11) * 4 + lane] * N[48 + l] + Hb[((3 * d + 2) * 15 + 14) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 3) * 16 + l] = w * (Hb[((3 * d + 0) * 15 + 1) * 4 + lane] * N[0 + l] + Hb[((3 * d + 0) * 15 + 4) * 4 + lane] * N[16 + l] + Hb[((3 * d + 0) * 15 + 7) * 4 + lane] * N[32 + l] + Hb[((3 * d + 0) * 15 + 10) * 4 + lane] * N[48 + l] + Hb[((3 * d + 0) * 15 + 13) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 4) * 16 + l] = w * (Hb[((3 * d + 0) * 15 + 2) * 4 + lane] * N[0 + l] + Hb[((3 * d + 0) * 15 + 5) * 4 + lane] * N[16 + l] + Hb[((3 * d + 0) * 15 + 8) * 4 + lane] * N[32 + l] + Hb[((3 * d + 0) * 15 + 11) * 4 + lane] * N[48 + l] + Hb[((3 * d + 0) * 15 + 14) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 5) * 16 + l] = w * (Hb[((3 * d + 1) * 15 + 2) * 4 + lane] * N[0 + l] + Hb[((3 * d + 1) * 15 + 5) * 4 + lane] * N[16 + l] + Hb[((3 * d + 1) * 15 + 8) * 4 + lane] * N[32 + l] + Hb[((3 * d + 1) * 15 + 11) * 4 + lane] * N[48 + l] + Hb[((3 * d + 1) * 15 + 14) * 4 + lane] * N[64 + l])
                # Kl[k][pair][l] += Σ_d N[d][k] HB[d][pair][l], 4 rows k at a time: each HB
                # value loaded serves 4 rows (a row at a time, the loads and stores of
                # Kl and HB outnumbered the multiply-adds, and bounded the loop).
                for k in range(0, 16, 4):
                    for idx in range(96):
                        h0 = HB[0 + idx]
                        h1 = HB[96 + idx]
                        h2 = HB[192 + idx]
                        h3 = HB[288 + idx]
                        h4 = HB[384 + idx]
                        Kl[(k + 0) * 96 + idx] += N[0 + k] * h0 + N[16 + k] * h1 + N[32 + k] * h2 + N[48 + k] * h3 + N[64 + k] * h4
                        Kl[(k + 1) * 96 + idx] += N[1 + k] * h0 + N[17 + k] * h1 + N[33 + k] * h2 + N[49 + k] * h3 + N[65 + k] * h4
                        Kl[(k + 2) * 96 + idx] += N[2 + k] * h0 + N[18 + k] * h1 + N[34 + k] * h2 + N[50 + k] * h3 + N[66 + k] * h4
                        Kl[(k + 3) * 96 + idx] += N[3 + k] * h0 + N[19 + k] * h1 + N[35 + k] * h2 + N[51 + k] * h3 + N[67 + k] * h4

    # w ∂W scattered back: S[o2][i][c][g2] = Σ_g1 Σ_(o1, o2) A[o1][g1][i] w ∂W[slot], one row at a
    # time along the points, then summed along p1.
    for r in range(15):
        for pt in range(npad):
            ga[r * 100 + pt] *= wt[pt]
    for i in range(4):
        for c in range(3):
            for pt in range(npad):
                Px[pt] = Ax[(4 + i) * 100 + pt] * ga[(0 + c) * 100 + pt] + Ax[(8 + i) * 100 + pt] * ga[(6 + c) * 100 + pt]
            r = ((0 + i) * 3 + c) * 10
            for g2 in range(5):
                S[r + g2] = Px[g2]
            for g1 in range(1, 5):      # (rows at a time: a sum down each column is a chain)
                for g2 in range(5):
                    S[r + g2] += Px[g1 * 5 + g2]
    for i in range(4):
        for c in range(3):
            for pt in range(npad):
                Px[pt] = Ax[(0 + i) * 100 + pt] * ga[(3 + c) * 100 + pt] + Ax[(4 + i) * 100 + pt] * ga[(9 + c) * 100 + pt]
            r = ((4 + i) * 3 + c) * 10
            for g2 in range(5):
                S[r + g2] = Px[g2]
            for g1 in range(1, 5):      # (rows at a time: a sum down each column is a chain)
                for g2 in range(5):
                    S[r + g2] += Px[g1 * 5 + g2]
    for i in range(4):
        for c in range(3):
            for pt in range(npad):
                Px[pt] = Ax[(0 + i) * 100 + pt] * ga[(12 + c) * 100 + pt]
            r = ((8 + i) * 3 + c) * 10
            for g2 in range(5):
                S[r + g2] = Px[g2]
            for g1 in range(1, 5):      # (rows at a time: a sum down each column is a chain)
                for g2 in range(5):
                    S[r + g2] += Px[g1 * 5 + g2]
    # Q = Σ_o,g2 B ⊗ S along p2: the twelve sums of one i side by side (a single running sum
    # is a chain of dependent additions, which left this short loop a third of the force's time)
    for i in range(4):
        for j in range(12):
            acc[j] = 0.0
        for o in range(3):
            for g2 in range(5):
                for j in range(4):
                    s = B[(o * 5 + g2) * 4 + j]
                    for c in range(3):
                        acc[3 * j + c] += s * S[((o * 4 + i) * 3 + c) * 10 + g2]
        for j in range(12):
            Q[12 * i + j] = acc[j]
    if mode == 2:
        for k in range(16):
            for l in range(16):
                K[(3 * k + 0) * 48 + 3 * l + 0] = Kl[k * 96 + 0 + l]
                K[(3 * k + 1) * 48 + 3 * l + 1] = Kl[k * 96 + 16 + l]
                K[(3 * k + 2) * 48 + 3 * l + 2] = Kl[k * 96 + 32 + l]
                K[(3 * k + 0) * 48 + 3 * l + 1] = Kl[k * 96 + 48 + l]
                K[(3 * k + 1) * 48 + 3 * l + 0] = Kl[l * 96 + 48 + k]
                K[(3 * k + 0) * 48 + 3 * l + 2] = Kl[k * 96 + 64 + l]
                K[(3 * k + 2) * 48 + 3 * l + 0] = Kl[l * 96 + 64 + k]
                K[(3 * k + 1) * 48 + 3 * l + 2] = Kl[k * 96 + 80 + l]
                K[(3 * k + 2) * 48 + 3 * l + 1] = Kl[l * 96 + 80 + k]


cdef void _element_4x4(const double* e, const double* A, const double* wA, const double* B,
                     const double* wB, const double* P, int mode, double* U, double* Q, double* K) noexcept nogil:
    # One element. A[o][g][i] = d^o s_i/dp1^o at point g (B likewise along p2); w are the
    # Gauss weights times the Jacobian. mode 0: energy U; 1: force Q; 2: Q and tangent K.
    # All points are held as rows [slot][point] of 100 (point = g1·n2 + g2, padded
    # with the last point to whole batches of 4, weight 0), so that gathering q,
    # evaluating ∂W and scattering w ∂W are each one loop along a row, which the compiler
    # puts on vector lanes; the _lanes kernels take 4 points of these rows at a time.
    cdef double S[360]     # [o2][i][c][g2]: point forces contracted along p1
    cdef double Ax[1200]       # [o1][i][point]: A[o1][g1][i]
    cdef double Bx[1200]       # [o2][j][point]: B[o2][g2][j]
    cdef double Tx[3600]       # [o2][i][c][point]: Σ_j B[o2][g2][j] e[4i + j][c], e along p2
    cdef double qa[1500]       # [slot][point]: q
    cdef double ga[1500]       # [slot][point]: ∂W, then w ∂W
    cdef double Wa[100]
    cdef double wt[100]            # w at each point, 0 on the padding
    cdef double Px[100]            # one row of S before its sum along p1
    cdef int gi1[100]
    cdef int gi2[100]
    cdef double acc[12]
    cdef int npts = 4 * 4, npad, p0, pt, lane, r
    cdef double Hb[900]   # [slot][lane]: ∂²W at the points of a batch
    cdef double N[80]      # [d][k]: B = N ⊗ I3 at the current point
    cdef double HB[480]    # [d][pair][l], pairs (c, cc) with c <= cc
    cdef double Kl[1536]   # [k][pair][l]: tangent with the shape index l innermost
    cdef double w, s, e0, e1, e2, e3
    cdef double h0, h1, h2, h3, h4  # HB's values, shared by a block of rows k
    cdef int o, i, j, c, g1, g2, d, k, l, idx
    npad = (npts + 3) // 4 * 4
    pt = 0
    for g1 in range(4):
        for g2 in range(4):
            gi1[pt] = g1
            gi2[pt] = g2
            wt[pt] = wA[g1] * wB[g2]
            pt += 1
    for pt in range(npts, npad):
        gi1[pt] = 4 - 1
        gi2[pt] = 4 - 1
        wt[pt] = 0.0
    # (copied row by row, the padding from the last point: an index table would make the
    # compiler gather, which costs more)
    for o in range(3):
        for i in range(4):
            r = o * 4 + i
            for g1 in range(4):
                s = A[(o * 4 + g1) * 4 + i]
                for g2 in range(4):
                    Ax[r * 100 + g1 * 4 + g2] = s
                    Bx[r * 100 + g1 * 4 + g2] = B[(o * 4 + g2) * 4 + i]
            for pt in range(npts, npad):
                Ax[r * 100 + pt] = Ax[r * 100 + npts - 1]
                Bx[r * 100 + pt] = Bx[r * 100 + npts - 1]
    # e contracted along p2 at every point, a row at a time (contracted at the n2 points of a
    # side and then copied along p1, a fifth of the force's time went in scalar stores)
    for o in range(3):
        for i in range(4):
            for c in range(3):
                r = (o * 4 + i) * 3 + c
                e0 = e[(4 * i) * 3 + c]
                e1 = e[(4 * i + 1) * 3 + c]
                e2 = e[(4 * i + 2) * 3 + c]
                e3 = e[(4 * i + 3) * 3 + c]
                for pt in range(npad):
                    Tx[r * 100 + pt] = (Bx[400 * o + pt] * e0 + Bx[400 * o + 100 + pt] * e1
                                                 + Bx[400 * o + 200 + pt] * e2
                                                 + Bx[400 * o + 300 + pt] * e3)
    # q at all points: slot 3·v + c of local vector v = (o1, o2) is Σ_i A[o1][g1][i] Tx[o2][i][c][point].
    for c in range(3):
        for pt in range(npad):
            qa[(0 + c) * 100 + pt] = (Ax[400 + pt] * Tx[(0 + c) * 100 + pt] + Ax[500 + pt] * Tx[(3 + c) * 100 + pt] + Ax[600 + pt] * Tx[(6 + c) * 100 + pt] + Ax[700 + pt] * Tx[(9 + c) * 100 + pt])
        for pt in range(npad):
            qa[(3 + c) * 100 + pt] = (Ax[0 + pt] * Tx[(12 + c) * 100 + pt] + Ax[100 + pt] * Tx[(15 + c) * 100 + pt] + Ax[200 + pt] * Tx[(18 + c) * 100 + pt] + Ax[300 + pt] * Tx[(21 + c) * 100 + pt])
        for pt in range(npad):
            qa[(6 + c) * 100 + pt] = (Ax[800 + pt] * Tx[(0 + c) * 100 + pt] + Ax[900 + pt] * Tx[(3 + c) * 100 + pt] + Ax[1000 + pt] * Tx[(6 + c) * 100 + pt] + Ax[1100 + pt] * Tx[(9 + c) * 100 + pt])
        for pt in range(npad):
            qa[(9 + c) * 100 + pt] = (Ax[400 + pt] * Tx[(12 + c) * 100 + pt] + Ax[500 + pt] * Tx[(15 + c) * 100 + pt] + Ax[600 + pt] * Tx[(18 + c) * 100 + pt] + Ax[700 + pt] * Tx[(21 + c) * 100 + pt])
        for pt in range(npad):
            qa[(12 + c) * 100 + pt] = (Ax[0 + pt] * Tx[(24 + c) * 100 + pt] + Ax[100 + pt] * Tx[(27 + c) * 100 + pt] + Ax[200 + pt] * Tx[(30 + c) * 100 + pt] + Ax[300 + pt] * Tx[(33 + c) * 100 + pt])
    if mode == 0:
        for p0 in range(0, npad, 4):
            _energy_density_lanes(&qa[p0], P, &Wa[p0])
        s = 0.0
        for pt in range(npad):
            s = s + wt[pt] * Wa[pt]
        U[0] = s
        return
    if mode == 1:
        for p0 in range(0, npad, 4):
            _energy_gradient_lanes(&qa[p0], P, &ga[p0])
    else:
        memset(Kl, 0, sizeof(Kl))
        for p0 in range(0, npad, 4):
            _energy_hessian_lanes(&qa[p0], P, &ga[p0], Hb)
            for lane in range(min(4, npts - p0)):
                pt = p0 + lane
                g1 = gi1[pt]
                g2 = gi2[pt]
                w = wt[pt]
                for i in range(4):
                    for j in range(4):
                        N[0 + 4 * i + j] = A[(1 * 4 + g1) * 4 + i] * B[(0 * 4 + g2) * 4 + j]
                        N[16 + 4 * i + j] = A[(0 * 4 + g1) * 4 + i] * B[(1 * 4 + g2) * 4 + j]
                        N[32 + 4 * i + j] = A[(2 * 4 + g1) * 4 + i] * B[(0 * 4 + g2) * 4 + j]
                        N[48 + 4 * i + j] = A[(1 * 4 + g1) * 4 + i] * B[(1 * 4 + g2) * 4 + j]
                        N[64 + 4 * i + j] = A[(0 * 4 + g1) * 4 + i] * B[(2 * 4 + g2) * 4 + j]
                # HB[d][pair][l] = w Σ_dd H[(d, c), (dd, cc)] N[dd][l] over the component pairs
                # c <= cc only: the tangent is symmetric, so K_(c,cc) = K_(cc,c)ᵀ.
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 0) * 16 + l] = w * (Hb[((3 * d + 0) * 15 + 0) * 4 + lane] * N[0 + l] + Hb[((3 * d + 0) * 15 + 3) * 4 + lane] * N[16 + l] + Hb[((3 * d + 0) * 15 + 6) * 4 + lane] * N[32 + l] + Hb[((3 * d + 0) * 15 + 9) * 4 + lane] * N[48 + l] + Hb[((3 * d + 0) * 15 + 12) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 1) * 16 + l] = w * (Hb[((3 * d + 1) * 15 + 1) * 4 + lane] * N[0 + l] + Hb[((3 * d + 1) * 15 + 4) * 4 + lane] * N[16 + l] + Hb[((3 * d + 1) * 15 + 7) * 4 + lane] * N[32 + l] + Hb[((3 * d + 1) * 15 + 10) * 4 + lane] * N[48 + l] + Hb[((3 * d + 1) * 15 + 13) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 2) * 16 + l] = w * (Hb[((3 * d + 2) * 15 + 2) * 4 + lane] * N[0 + l] + Hb[((3 * d + 2) * 15 + 5) * 4 + lane] * N[16 + l] + Hb[((3 * d + 2) * 15 + 8) * 4 + lane] * N[32 + l] + Hb[((3 * d + 2) * 15 + 11) * 4 + lane] * N[48 + l] + Hb[((3 * d + 2) * 15 + 14) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 3) * 16 + l] = w * (Hb[((3 * d + 0) * 15 + 1) * 4 + lane] * N[0 + l] + Hb[((3 * d + 0) * 15 + 4) * 4 + lane] * N[16 + l] + Hb[((3 * d + 0) * 15 + 7) * 4 + lane] * N[32 + l] + Hb[((3 * d + 0) * 15 + 10) * 4 + lane] * N[48 + l] + Hb[((3 * d + 0) * 15 + 13) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 4) * 16 + l] = w * (Hb[((3 * d + 0) * 15 + 2) * 4 + lane] * N[0 + l] + Hb[((3 * d + 0) * 15 + 5) * 4 + lane] * N[16 + l] + Hb[((3 * d + 0) * 15 + 8) * 4 + lane] * N[32 + l] + Hb[((3 * d + 0) * 15 + 11) * 4 + lane] * N[48 + l] + Hb[((3 * d + 0) * 15 + 14) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 5) * 16 + l] = w * (Hb[((3 * d + 1) * 15 + 2) * 4 + lane] * N[0 + l] + Hb[((3 * d + 1) * 15 + 5) * 4 + lane] * N[16 + l] + Hb[((3 * d + 1) * 15 + 8) * 4 + lane] * N[32 + l] + Hb[((3 * d + 1) * 15 + 11) * 4 + lane] * N[48 + l] + Hb[((3 * d + 1) * 15 + 14) * 4 + lane] * N[64 + l])
                # Kl[k][pair][l] += Σ_d N[d][k] HB[d][pair][l], 4 rows k at a time: each HB
                # value loaded serves 4 rows (a row at a time, the loads and stores of
                # Kl and HB outnumbered the multiply-adds, and bounded the loop).
                for k in range(0, 16, 4):
                    for idx in range(96):
                        h0 = HB[0 + idx]
                        h1 = HB[96 + idx]
                        h2 = HB[192 + idx]
                        h3 = HB[288 + idx]
                        h4 = HB[384 + idx]
                        Kl[(k + 0) * 96 + idx] += N[0 + k] * h0 + N[16 + k] * h1 + N[32 + k] * h2 + N[48 + k] * h3 + N[64 + k] * h4
                        Kl[(k + 1) * 96 + idx] += N[1 + k] * h0 + N[17 + k] * h1 + N[33 + k] * h2 + N[49 + k] * h3 + N[65 + k] * h4
                        Kl[(k + 2) * 96 + idx] += N[2 + k] * h0 + N[18 + k] * h1 + N[34 + k] * h2 + N[50 + k] * h3 + N[66 + k] * h4
                        Kl[(k + 3) * 96 + idx] += N[3 + k] * h0 + N[19 + k] * h1 + N[35 + k] * h2 + N[51 + k] * h3 + N[67 + k] * h4

    # w ∂W scattered back: S[o2][i][c][g2] = Σ_g1 Σ_(o1, o2) A[o1][g1][i] w ∂W[slot], one row at a
    # time along the points, then summed along p1.
    for r in range(15):
        for pt in range(npad):
            ga[r * 100 + pt] *= wt[pt]
    for i in range(4):
        for c in range(3):
            for pt in range(npad):
                Px[pt] = Ax[(4 + i) * 100 + pt] * ga[(0 + c) * 100 + pt] + Ax[(8 + i) * 100 + pt] * ga[(6 + c) * 100 + pt]
            r = ((0 + i) * 3 + c) * 10
            for g2 in range(4):
                S[r + g2] = Px[g2]
            for g1 in range(1, 4):      # (rows at a time: a sum down each column is a chain)
                for g2 in range(4):
                    S[r + g2] += Px[g1 * 4 + g2]
    for i in range(4):
        for c in range(3):
            for pt in range(npad):
                Px[pt] = Ax[(0 + i) * 100 + pt] * ga[(3 + c) * 100 + pt] + Ax[(4 + i) * 100 + pt] * ga[(9 + c) * 100 + pt]
            r = ((4 + i) * 3 + c) * 10
            for g2 in range(4):
                S[r + g2] = Px[g2]
            for g1 in range(1, 4):      # (rows at a time: a sum down each column is a chain)
                for g2 in range(4):
                    S[r + g2] += Px[g1 * 4 + g2]
    for i in range(4):
        for c in range(3):
            for pt in range(npad):
                Px[pt] = Ax[(0 + i) * 100 + pt] * ga[(12 + c) * 100 + pt]
            r = ((8 + i) * 3 + c) * 10
            for g2 in range(4):
                S[r + g2] = Px[g2]
            for g1 in range(1, 4):      # (rows at a time: a sum down each column is a chain)
                for g2 in range(4):
                    S[r + g2] += Px[g1 * 4 + g2]
    # Q = Σ_o,g2 B ⊗ S along p2: the twelve sums of one i side by side (a single running sum
    # is a chain of dependent additions, which left this short loop a third of the force's time)
    for i in range(4):
        for j in range(12):
            acc[j] = 0.0
        for o in range(3):
            for g2 in range(4):
                for j in range(4):
                    s = B[(o * 4 + g2) * 4 + j]
                    for c in range(3):
                        acc[3 * j + c] += s * S[((o * 4 + i) * 3 + c) * 10 + g2]
        for j in range(12):
            Q[12 * i + j] = acc[j]
    if mode == 2:
        for k in range(16):
            for l in range(16):
                K[(3 * k + 0) * 48 + 3 * l + 0] = Kl[k * 96 + 0 + l]
                K[(3 * k + 1) * 48 + 3 * l + 1] = Kl[k * 96 + 16 + l]
                K[(3 * k + 2) * 48 + 3 * l + 2] = Kl[k * 96 + 32 + l]
                K[(3 * k + 0) * 48 + 3 * l + 1] = Kl[k * 96 + 48 + l]
                K[(3 * k + 1) * 48 + 3 * l + 0] = Kl[l * 96 + 48 + k]
                K[(3 * k + 0) * 48 + 3 * l + 2] = Kl[k * 96 + 64 + l]
                K[(3 * k + 2) * 48 + 3 * l + 0] = Kl[l * 96 + 64 + k]
                K[(3 * k + 1) * 48 + 3 * l + 2] = Kl[k * 96 + 80 + l]
                K[(3 * k + 2) * 48 + 3 * l + 1] = Kl[l * 96 + 80 + k]


cdef void _element_2x2(const double* e, const double* A, const double* wA, const double* B,
                     const double* wB, const double* P, int mode, double* U, double* Q, double* K) noexcept nogil:
    # One element. A[o][g][i] = d^o s_i/dp1^o at point g (B likewise along p2); w are the
    # Gauss weights times the Jacobian. mode 0: energy U; 1: force Q; 2: Q and tangent K.
    # All points are held as rows [slot][point] of 100 (point = g1·n2 + g2, padded
    # with the last point to whole batches of 4, weight 0), so that gathering q,
    # evaluating ∂W and scattering w ∂W are each one loop along a row, which the compiler
    # puts on vector lanes; the _lanes kernels take 4 points of these rows at a time.
    cdef double S[360]     # [o2][i][c][g2]: point forces contracted along p1
    cdef double Ax[1200]       # [o1][i][point]: A[o1][g1][i]
    cdef double Bx[1200]       # [o2][j][point]: B[o2][g2][j]
    cdef double Tx[3600]       # [o2][i][c][point]: Σ_j B[o2][g2][j] e[4i + j][c], e along p2
    cdef double qa[1500]       # [slot][point]: q
    cdef double ga[1500]       # [slot][point]: ∂W, then w ∂W
    cdef double Wa[100]
    cdef double wt[100]            # w at each point, 0 on the padding
    cdef double Px[100]            # one row of S before its sum along p1
    cdef int gi1[100]
    cdef int gi2[100]
    cdef double acc[12]
    cdef int npts = 2 * 2, npad, p0, pt, lane, r
    cdef double Hb[900]   # [slot][lane]: ∂²W at the points of a batch
    cdef double N[80]      # [d][k]: B = N ⊗ I3 at the current point
    cdef double HB[480]    # [d][pair][l], pairs (c, cc) with c <= cc
    cdef double Kl[1536]   # [k][pair][l]: tangent with the shape index l innermost
    cdef double w, s, e0, e1, e2, e3
    cdef double h0, h1, h2, h3, h4  # HB's values, shared by a block of rows k
    cdef int o, i, j, c, g1, g2, d, k, l, idx
    npad = (npts + 3) // 4 * 4
    pt = 0
    for g1 in range(2):
        for g2 in range(2):
            gi1[pt] = g1
            gi2[pt] = g2
            wt[pt] = wA[g1] * wB[g2]
            pt += 1
    for pt in range(npts, npad):
        gi1[pt] = 2 - 1
        gi2[pt] = 2 - 1
        wt[pt] = 0.0
    # (copied row by row, the padding from the last point: an index table would make the
    # compiler gather, which costs more)
    for o in range(3):
        for i in range(4):
            r = o * 4 + i
            for g1 in range(2):
                s = A[(o * 2 + g1) * 4 + i]
                for g2 in range(2):
                    Ax[r * 100 + g1 * 2 + g2] = s
                    Bx[r * 100 + g1 * 2 + g2] = B[(o * 2 + g2) * 4 + i]
            for pt in range(npts, npad):
                Ax[r * 100 + pt] = Ax[r * 100 + npts - 1]
                Bx[r * 100 + pt] = Bx[r * 100 + npts - 1]
    # e contracted along p2 at every point, a row at a time (contracted at the n2 points of a
    # side and then copied along p1, a fifth of the force's time went in scalar stores)
    for o in range(3):
        for i in range(4):
            for c in range(3):
                r = (o * 4 + i) * 3 + c
                e0 = e[(4 * i) * 3 + c]
                e1 = e[(4 * i + 1) * 3 + c]
                e2 = e[(4 * i + 2) * 3 + c]
                e3 = e[(4 * i + 3) * 3 + c]
                for pt in range(npad):
                    Tx[r * 100 + pt] = (Bx[400 * o + pt] * e0 + Bx[400 * o + 100 + pt] * e1
                                                 + Bx[400 * o + 200 + pt] * e2
                                                 + Bx[400 * o + 300 + pt] * e3)
    # q at all points: slot 3·v + c of local vector v = (o1, o2) is Σ_i A[o1][g1][i] Tx[o2][i][c][point].
    for c in range(3):
        for pt in range(npad):
            qa[(0 + c) * 100 + pt] = (Ax[400 + pt] * Tx[(0 + c) * 100 + pt] + Ax[500 + pt] * Tx[(3 + c) * 100 + pt] + Ax[600 + pt] * Tx[(6 + c) * 100 + pt] + Ax[700 + pt] * Tx[(9 + c) * 100 + pt])
        for pt in range(npad):
            qa[(3 + c) * 100 + pt] = (Ax[0 + pt] * Tx[(12 + c) * 100 + pt] + Ax[100 + pt] * Tx[(15 + c) * 100 + pt] + Ax[200 + pt] * Tx[(18 + c) * 100 + pt] + Ax[300 + pt] * Tx[(21 + c) * 100 + pt])
        for pt in range(npad):
            qa[(6 + c) * 100 + pt] = (Ax[800 + pt] * Tx[(0 + c) * 100 + pt] + Ax[900 + pt] * Tx[(3 + c) * 100 + pt] + Ax[1000 + pt] * Tx[(6 + c) * 100 + pt] + Ax[1100 + pt] * Tx[(9 + c) * 100 + pt])
        for pt in range(npad):
            qa[(9 + c) * 100 + pt] = (Ax[400 + pt] * Tx[(12 + c) * 100 + pt] + Ax[500 + pt] * Tx[(15 + c) * 100 + pt] + Ax[600 + pt] * Tx[(18 + c) * 100 + pt] + Ax[700 + pt] * Tx[(21 + c) * 100 + pt])
        for pt in range(npad):
            qa[(12 + c) * 100 + pt] = (Ax[0 + pt] * Tx[(24 + c) * 100 + pt] + Ax[100 + pt] * Tx[(27 + c) * 100 + pt] + Ax[200 + pt] * Tx[(30 + c) * 100 + pt] + Ax[300 + pt] * Tx[(33 + c) * 100 + pt])
    if mode == 0:
        for p0 in range(0, npad, 4):
            _energy_density_lanes(&qa[p0], P, &Wa[p0])
        s = 0.0
        for pt in range(npad):
            s = s + wt[pt] * Wa[pt]
        U[0] = s
        return
    if mode == 1:
        for p0 in range(0, npad, 4):
            _energy_gradient_lanes(&qa[p0], P, &ga[p0])
    else:
        memset(Kl, 0, sizeof(Kl))
        for p0 in range(0, npad, 4):
            _energy_hessian_lanes(&qa[p0], P, &ga[p0], Hb)
            for lane in range(min(4, npts - p0)):
                pt = p0 + lane
                g1 = gi1[pt]
                g2 = gi2[pt]
                w = wt[pt]
                for i in range(4):
                    for j in range(4):
                        N[0 + 4 * i + j] = A[(1 * 2 + g1) * 4 + i] * B[(0 * 2 + g2) * 4 + j]
                        N[16 + 4 * i + j] = A[(0 * 2 + g1) * 4 + i] * B[(1 * 2 + g2) * 4 + j]
                        N[32 + 4 * i + j] = A[(2 * 2 + g1) * 4 + i] * B[(0 * 2 + g2) * 4 + j]
                        N[48 + 4 * i + j] = A[(1 * 2 + g1) * 4 + i] * B[(1 * 2 + g2) * 4 + j]
                        N[64 + 4 * i + j] = A[(0 * 2 + g1) * 4 + i] * B[(2 * 2 + g2) * 4 + j]
                # HB[d][pair][l] = w Σ_dd H[(d, c), (dd, cc)] N[dd][l] over the component pairs
                # c <= cc only: the tangent is symmetric, so K_(c,cc) = K_(cc,c)ᵀ.
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 0) * 16 + l] = w * (Hb[((3 * d + 0) * 15 + 0) * 4 + lane] * N[0 + l] + Hb[((3 * d + 0) * 15 + 3) * 4 + lane] * N[16 + l] + Hb[((3 * d + 0) * 15 + 6) * 4 + lane] * N[32 + l] + Hb[((3 * d + 0) * 15 + 9) * 4 + lane] * N[48 + l] + Hb[((3 * d + 0) * 15 + 12) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 1) * 16 + l] = w * (Hb[((3 * d + 1) * 15 + 1) * 4 + lane] * N[0 + l] + Hb[((3 * d + 1) * 15 + 4) * 4 + lane] * N[16 + l] + Hb[((3 * d + 1) * 15 + 7) * 4 + lane] * N[32 + l] + Hb[((3 * d + 1) * 15 + 10) * 4 + lane] * N[48 + l] + Hb[((3 * d + 1) * 15 + 13) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 2) * 16 + l] = w * (Hb[((3 * d + 2) * 15 + 2) * 4 + lane] * N[0 + l] + Hb[((3 * d + 2) * 15 + 5) * 4 + lane] * N[16 + l] + Hb[((3 * d + 2) * 15 + 8) * 4 + lane] * N[32 + l] + Hb[((3 * d + 2) * 15 + 11) * 4 + lane] * N[48 + l] + Hb[((3 * d + 2) * 15 + 14) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 3) * 16 + l] = w * (Hb[((3 * d + 0) * 15 + 1) * 4 + lane] * N[0 + l] + Hb[((3 * d + 0) * 15 + 4) * 4 + lane] * N[16 + l] + Hb[((3 * d + 0) * 15 + 7) * 4 + lane] * N[32 + l] + Hb[((3 * d + 0) * 15 + 10) * 4 + lane] * N[48 + l] + Hb[((3 * d + 0) * 15 + 13) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 4) * 16 + l] = w * (Hb[((3 * d + 0) * 15 + 2) * 4 + lane] * N[0 + l] + Hb[((3 * d + 0) * 15 + 5) * 4 + lane] * N[16 + l] + Hb[((3 * d + 0) * 15 + 8) * 4 + lane] * N[32 + l] + Hb[((3 * d + 0) * 15 + 11) * 4 + lane] * N[48 + l] + Hb[((3 * d + 0) * 15 + 14) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 5) * 16 + l] = w * (Hb[((3 * d + 1) * 15 + 2) * 4 + lane] * N[0 + l] + Hb[((3 * d + 1) * 15 + 5) * 4 + lane] * N[16 + l] + Hb[((3 * d + 1) * 15 + 8) * 4 + lane] * N[32 + l] + Hb[((3 * d + 1) * 15 + 11) * 4 + lane] * N[48 + l] + Hb[((3 * d + 1) * 15 + 14) * 4 + lane] * N[64 + l])
                # Kl[k][pair][l] += Σ_d N[d][k] HB[d][pair][l], 4 rows k at a time: each HB
                # value loaded serves 4 rows (a row at a time, the loads and stores of
                # Kl and HB outnumbered the multiply-adds, and bounded the loop).
                for k in range(0, 16, 4):
                    for idx in range(96):
                        h0 = HB[0 + idx]
                        h1 = HB[96 + idx]
                        h2 = HB[192 + idx]
                        h3 = HB[288 + idx]
                        h4 = HB[384 + idx]
                        Kl[(k + 0) * 96 + idx] += N[0 + k] * h0 + N[16 + k] * h1 + N[32 + k] * h2 + N[48 + k] * h3 + N[64 + k] * h4
                        Kl[(k + 1) * 96 + idx] += N[1 + k] * h0 + N[17 + k] * h1 + N[33 + k] * h2 + N[49 + k] * h3 + N[65 + k] * h4
                        Kl[(k + 2) * 96 + idx] += N[2 + k] * h0 + N[18 + k] * h1 + N[34 + k] * h2 + N[50 + k] * h3 + N[66 + k] * h4
                        Kl[(k + 3) * 96 + idx] += N[3 + k] * h0 + N[19 + k] * h1 + N[35 + k] * h2 + N[51 + k] * h3 + N[67 + k] * h4

    # w ∂W scattered back: S[o2][i][c][g2] = Σ_g1 Σ_(o1, o2) A[o1][g1][i] w ∂W[slot], one row at a
    # time along the points, then summed along p1.
    for r in range(15):
        for pt in range(npad):
            ga[r * 100 + pt] *= wt[pt]
    for i in range(4):
        for c in range(3):
            for pt in range(npad):
                Px[pt] = Ax[(4 + i) * 100 + pt] * ga[(0 + c) * 100 + pt] + Ax[(8 + i) * 100 + pt] * ga[(6 + c) * 100 + pt]
            r = ((0 + i) * 3 + c) * 10
            for g2 in range(2):
                S[r + g2] = Px[g2]
            for g1 in range(1, 2):      # (rows at a time: a sum down each column is a chain)
                for g2 in range(2):
                    S[r + g2] += Px[g1 * 2 + g2]
    for i in range(4):
        for c in range(3):
            for pt in range(npad):
                Px[pt] = Ax[(0 + i) * 100 + pt] * ga[(3 + c) * 100 + pt] + Ax[(4 + i) * 100 + pt] * ga[(9 + c) * 100 + pt]
            r = ((4 + i) * 3 + c) * 10
            for g2 in range(2):
                S[r + g2] = Px[g2]
            for g1 in range(1, 2):      # (rows at a time: a sum down each column is a chain)
                for g2 in range(2):
                    S[r + g2] += Px[g1 * 2 + g2]
    for i in range(4):
        for c in range(3):
            for pt in range(npad):
                Px[pt] = Ax[(0 + i) * 100 + pt] * ga[(12 + c) * 100 + pt]
            r = ((8 + i) * 3 + c) * 10
            for g2 in range(2):
                S[r + g2] = Px[g2]
            for g1 in range(1, 2):      # (rows at a time: a sum down each column is a chain)
                for g2 in range(2):
                    S[r + g2] += Px[g1 * 2 + g2]
    # Q = Σ_o,g2 B ⊗ S along p2: the twelve sums of one i side by side (a single running sum
    # is a chain of dependent additions, which left this short loop a third of the force's time)
    for i in range(4):
        for j in range(12):
            acc[j] = 0.0
        for o in range(3):
            for g2 in range(2):
                for j in range(4):
                    s = B[(o * 2 + g2) * 4 + j]
                    for c in range(3):
                        acc[3 * j + c] += s * S[((o * 4 + i) * 3 + c) * 10 + g2]
        for j in range(12):
            Q[12 * i + j] = acc[j]
    if mode == 2:
        for k in range(16):
            for l in range(16):
                K[(3 * k + 0) * 48 + 3 * l + 0] = Kl[k * 96 + 0 + l]
                K[(3 * k + 1) * 48 + 3 * l + 1] = Kl[k * 96 + 16 + l]
                K[(3 * k + 2) * 48 + 3 * l + 2] = Kl[k * 96 + 32 + l]
                K[(3 * k + 0) * 48 + 3 * l + 1] = Kl[k * 96 + 48 + l]
                K[(3 * k + 1) * 48 + 3 * l + 0] = Kl[l * 96 + 48 + k]
                K[(3 * k + 0) * 48 + 3 * l + 2] = Kl[k * 96 + 64 + l]
                K[(3 * k + 2) * 48 + 3 * l + 0] = Kl[l * 96 + 64 + k]
                K[(3 * k + 1) * 48 + 3 * l + 2] = Kl[k * 96 + 80 + l]
                K[(3 * k + 2) * 48 + 3 * l + 1] = Kl[l * 96 + 80 + k]


cdef void _element_3x3(const double* e, const double* A, const double* wA, const double* B,
                     const double* wB, const double* P, int mode, double* U, double* Q, double* K) noexcept nogil:
    # One element. A[o][g][i] = d^o s_i/dp1^o at point g (B likewise along p2); w are the
    # Gauss weights times the Jacobian. mode 0: energy U; 1: force Q; 2: Q and tangent K.
    # All points are held as rows [slot][point] of 100 (point = g1·n2 + g2, padded
    # with the last point to whole batches of 4, weight 0), so that gathering q,
    # evaluating ∂W and scattering w ∂W are each one loop along a row, which the compiler
    # puts on vector lanes; the _lanes kernels take 4 points of these rows at a time.
    cdef double S[360]     # [o2][i][c][g2]: point forces contracted along p1
    cdef double Ax[1200]       # [o1][i][point]: A[o1][g1][i]
    cdef double Bx[1200]       # [o2][j][point]: B[o2][g2][j]
    cdef double Tx[3600]       # [o2][i][c][point]: Σ_j B[o2][g2][j] e[4i + j][c], e along p2
    cdef double qa[1500]       # [slot][point]: q
    cdef double ga[1500]       # [slot][point]: ∂W, then w ∂W
    cdef double Wa[100]
    cdef double wt[100]            # w at each point, 0 on the padding
    cdef double Px[100]            # one row of S before its sum along p1
    cdef int gi1[100]
    cdef int gi2[100]
    cdef double acc[12]
    cdef int npts = 3 * 3, npad, p0, pt, lane, r
    cdef double Hb[900]   # [slot][lane]: ∂²W at the points of a batch
    cdef double N[80]      # [d][k]: B = N ⊗ I3 at the current point
    cdef double HB[480]    # [d][pair][l], pairs (c, cc) with c <= cc
    cdef double Kl[1536]   # [k][pair][l]: tangent with the shape index l innermost
    cdef double w, s, e0, e1, e2, e3
    cdef double h0, h1, h2, h3, h4  # HB's values, shared by a block of rows k
    cdef int o, i, j, c, g1, g2, d, k, l, idx
    npad = (npts + 3) // 4 * 4
    pt = 0
    for g1 in range(3):
        for g2 in range(3):
            gi1[pt] = g1
            gi2[pt] = g2
            wt[pt] = wA[g1] * wB[g2]
            pt += 1
    for pt in range(npts, npad):
        gi1[pt] = 3 - 1
        gi2[pt] = 3 - 1
        wt[pt] = 0.0
    # (copied row by row, the padding from the last point: an index table would make the
    # compiler gather, which costs more)
    for o in range(3):
        for i in range(4):
            r = o * 4 + i
            for g1 in range(3):
                s = A[(o * 3 + g1) * 4 + i]
                for g2 in range(3):
                    Ax[r * 100 + g1 * 3 + g2] = s
                    Bx[r * 100 + g1 * 3 + g2] = B[(o * 3 + g2) * 4 + i]
            for pt in range(npts, npad):
                Ax[r * 100 + pt] = Ax[r * 100 + npts - 1]
                Bx[r * 100 + pt] = Bx[r * 100 + npts - 1]
    # e contracted along p2 at every point, a row at a time (contracted at the n2 points of a
    # side and then copied along p1, a fifth of the force's time went in scalar stores)
    for o in range(3):
        for i in range(4):
            for c in range(3):
                r = (o * 4 + i) * 3 + c
                e0 = e[(4 * i) * 3 + c]
                e1 = e[(4 * i + 1) * 3 + c]
                e2 = e[(4 * i + 2) * 3 + c]
                e3 = e[(4 * i + 3) * 3 + c]
                for pt in range(npad):
                    Tx[r * 100 + pt] = (Bx[400 * o + pt] * e0 + Bx[400 * o + 100 + pt] * e1
                                                 + Bx[400 * o + 200 + pt] * e2
                                                 + Bx[400 * o + 300 + pt] * e3)
    # q at all points: slot 3·v + c of local vector v = (o1, o2) is Σ_i A[o1][g1][i] Tx[o2][i][c][point].
    for c in range(3):
        for pt in range(npad):
            qa[(0 + c) * 100 + pt] = (Ax[400 + pt] * Tx[(0 + c) * 100 + pt] + Ax[500 + pt] * Tx[(3 + c) * 100 + pt] + Ax[600 + pt] * Tx[(6 + c) * 100 + pt] + Ax[700 + pt] * Tx[(9 + c) * 100 + pt])
        for pt in range(npad):
            qa[(3 + c) * 100 + pt] = (Ax[0 + pt] * Tx[(12 + c) * 100 + pt] + Ax[100 + pt] * Tx[(15 + c) * 100 + pt] + Ax[200 + pt] * Tx[(18 + c) * 100 + pt] + Ax[300 + pt] * Tx[(21 + c) * 100 + pt])
        for pt in range(npad):
            qa[(6 + c) * 100 + pt] = (Ax[800 + pt] * Tx[(0 + c) * 100 + pt] + Ax[900 + pt] * Tx[(3 + c) * 100 + pt] + Ax[1000 + pt] * Tx[(6 + c) * 100 + pt] + Ax[1100 + pt] * Tx[(9 + c) * 100 + pt])
        for pt in range(npad):
            qa[(9 + c) * 100 + pt] = (Ax[400 + pt] * Tx[(12 + c) * 100 + pt] + Ax[500 + pt] * Tx[(15 + c) * 100 + pt] + Ax[600 + pt] * Tx[(18 + c) * 100 + pt] + Ax[700 + pt] * Tx[(21 + c) * 100 + pt])
        for pt in range(npad):
            qa[(12 + c) * 100 + pt] = (Ax[0 + pt] * Tx[(24 + c) * 100 + pt] + Ax[100 + pt] * Tx[(27 + c) * 100 + pt] + Ax[200 + pt] * Tx[(30 + c) * 100 + pt] + Ax[300 + pt] * Tx[(33 + c) * 100 + pt])
    if mode == 0:
        for p0 in range(0, npad, 4):
            _energy_density_lanes(&qa[p0], P, &Wa[p0])
        s = 0.0
        for pt in range(npad):
            s = s + wt[pt] * Wa[pt]
        U[0] = s
        return
    if mode == 1:
        for p0 in range(0, npad, 4):
            _energy_gradient_lanes(&qa[p0], P, &ga[p0])
    else:
        memset(Kl, 0, sizeof(Kl))
        for p0 in range(0, npad, 4):
            _energy_hessian_lanes(&qa[p0], P, &ga[p0], Hb)
            for lane in range(min(4, npts - p0)):
                pt = p0 + lane
                g1 = gi1[pt]
                g2 = gi2[pt]
                w = wt[pt]
                for i in range(4):
                    for j in range(4):
                        N[0 + 4 * i + j] = A[(1 * 3 + g1) * 4 + i] * B[(0 * 3 + g2) * 4 + j]
                        N[16 + 4 * i + j] = A[(0 * 3 + g1) * 4 + i] * B[(1 * 3 + g2) * 4 + j]
                        N[32 + 4 * i + j] = A[(2 * 3 + g1) * 4 + i] * B[(0 * 3 + g2) * 4 + j]
                        N[48 + 4 * i + j] = A[(1 * 3 + g1) * 4 + i] * B[(1 * 3 + g2) * 4 + j]
                        N[64 + 4 * i + j] = A[(0 * 3 + g1) * 4 + i] * B[(2 * 3 + g2) * 4 + j]
                # HB[d][pair][l] = w Σ_dd H[(d, c), (dd, cc)] N[dd][l] over the component pairs
                # c <= cc only: the tangent is symmetric, so K_(c,cc) = K_(cc,c)ᵀ.
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 0) * 16 + l] = w * (Hb[((3 * d + 0) * 15 + 0) * 4 + lane] * N[0 + l] + Hb[((3 * d + 0) * 15 + 3) * 4 + lane] * N[16 + l] + Hb[((3 * d + 0) * 15 + 6) * 4 + lane] * N[32 + l] + Hb[((3 * d + 0) * 15 + 9) * 4 + lane] * N[48 + l] + Hb[((3 * d + 0) * 15 + 12) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 1) * 16 + l] = w * (Hb[((3 * d + 1) * 15 + 1) * 4 + lane] * N[0 + l] + Hb[((3 * d + 1) * 15 + 4) * 4 + lane] * N[16 + l] + Hb[((3 * d + 1) * 15 + 7) * 4 + lane] * N[32 + l] + Hb[((3 * d + 1) * 15 + 10) * 4 + lane] * N[48 + l] + Hb[((3 * d + 1) * 15 + 13) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 2) * 16 + l] = w * (Hb[((3 * d + 2) * 15 + 2) * 4 + lane] * N[0 + l] + Hb[((3 * d + 2) * 15 + 5) * 4 + lane] * N[16 + l] + Hb[((3 * d + 2) * 15 + 8) * 4 + lane] * N[32 + l] + Hb[((3 * d + 2) * 15 + 11) * 4 + lane] * N[48 + l] + Hb[((3 * d + 2) * 15 + 14) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 3) * 16 + l] = w * (Hb[((3 * d + 0) * 15 + 1) * 4 + lane] * N[0 + l] + Hb[((3 * d + 0) * 15 + 4) * 4 + lane] * N[16 + l] + Hb[((3 * d + 0) * 15 + 7) * 4 + lane] * N[32 + l] + Hb[((3 * d + 0) * 15 + 10) * 4 + lane] * N[48 + l] + Hb[((3 * d + 0) * 15 + 13) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 4) * 16 + l] = w * (Hb[((3 * d + 0) * 15 + 2) * 4 + lane] * N[0 + l] + Hb[((3 * d + 0) * 15 + 5) * 4 + lane] * N[16 + l] + Hb[((3 * d + 0) * 15 + 8) * 4 + lane] * N[32 + l] + Hb[((3 * d + 0) * 15 + 11) * 4 + lane] * N[48 + l] + Hb[((3 * d + 0) * 15 + 14) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 5) * 16 + l] = w * (Hb[((3 * d + 1) * 15 + 2) * 4 + lane] * N[0 + l] + Hb[((3 * d + 1) * 15 + 5) * 4 + lane] * N[16 + l] + Hb[((3 * d + 1) * 15 + 8) * 4 + lane] * N[32 + l] + Hb[((3 * d + 1) * 15 + 11) * 4 + lane] * N[48 + l] + Hb[((3 * d + 1) * 15 + 14) * 4 + lane] * N[64 + l])
                # Kl[k][pair][l] += Σ_d N[d][k] HB[d][pair][l], 4 rows k at a time: each HB
                # value loaded serves 4 rows (a row at a time, the loads and stores of
                # Kl and HB outnumbered the multiply-adds, and bounded the loop).
                for k in range(0, 16, 4):
                    for idx in range(96):
                        h0 = HB[0 + idx]
                        h1 = HB[96 + idx]
                        h2 = HB[192 + idx]
                        h3 = HB[288 + idx]
                        h4 = HB[384 + idx]
                        Kl[(k + 0) * 96 + idx] += N[0 + k] * h0 + N[16 + k] * h1 + N[32 + k] * h2 + N[48 + k] * h3 + N[64 + k] * h4
                        Kl[(k + 1) * 96 + idx] += N[1 + k] * h0 + N[17 + k] * h1 + N[33 + k] * h2 + N[49 + k] * h3 + N[65 + k] * h4
                        Kl[(k + 2) * 96 + idx] += N[2 + k] * h0 + N[18 + k] * h1 + N[34 + k] * h2 + N[50 + k] * h3 + N[66 + k] * h4
                        Kl[(k + 3) * 96 + idx] += N[3 + k] * h0 + N[19 + k] * h1 + N[35 + k] * h2 + N[51 + k] * h3 + N[67 + k] * h4

    # w ∂W scattered back: S[o2][i][c][g2] = Σ_g1 Σ_(o1, o2) A[o1][g1][i] w ∂W[slot], one row at a
    # time along the points, then summed along p1.
    for r in range(15):
        for pt in range(npad):
            ga[r * 100 + pt] *= wt[pt]
    for i in range(4):
        for c in range(3):
            for pt in range(npad):
                Px[pt] = Ax[(4 + i) * 100 + pt] * ga[(0 + c) * 100 + pt] + Ax[(8 + i) * 100 + pt] * ga[(6 + c) * 100 + pt]
            r = ((0 + i) * 3 + c) * 10
            for g2 in range(3):
                S[r + g2] = Px[g2]
            for g1 in range(1, 3):      # (rows at a time: a sum down each column is a chain)
                for g2 in range(3):
                    S[r + g2] += Px[g1 * 3 + g2]
    for i in range(4):
        for c in range(3):
            for pt in range(npad):
                Px[pt] = Ax[(0 + i) * 100 + pt] * ga[(3 + c) * 100 + pt] + Ax[(4 + i) * 100 + pt] * ga[(9 + c) * 100 + pt]
            r = ((4 + i) * 3 + c) * 10
            for g2 in range(3):
                S[r + g2] = Px[g2]
            for g1 in range(1, 3):      # (rows at a time: a sum down each column is a chain)
                for g2 in range(3):
                    S[r + g2] += Px[g1 * 3 + g2]
    for i in range(4):
        for c in range(3):
            for pt in range(npad):
                Px[pt] = Ax[(0 + i) * 100 + pt] * ga[(12 + c) * 100 + pt]
            r = ((8 + i) * 3 + c) * 10
            for g2 in range(3):
                S[r + g2] = Px[g2]
            for g1 in range(1, 3):      # (rows at a time: a sum down each column is a chain)
                for g2 in range(3):
                    S[r + g2] += Px[g1 * 3 + g2]
    # Q = Σ_o,g2 B ⊗ S along p2: the twelve sums of one i side by side (a single running sum
    # is a chain of dependent additions, which left this short loop a third of the force's time)
    for i in range(4):
        for j in range(12):
            acc[j] = 0.0
        for o in range(3):
            for g2 in range(3):
                for j in range(4):
                    s = B[(o * 3 + g2) * 4 + j]
                    for c in range(3):
                        acc[3 * j + c] += s * S[((o * 4 + i) * 3 + c) * 10 + g2]
        for j in range(12):
            Q[12 * i + j] = acc[j]
    if mode == 2:
        for k in range(16):
            for l in range(16):
                K[(3 * k + 0) * 48 + 3 * l + 0] = Kl[k * 96 + 0 + l]
                K[(3 * k + 1) * 48 + 3 * l + 1] = Kl[k * 96 + 16 + l]
                K[(3 * k + 2) * 48 + 3 * l + 2] = Kl[k * 96 + 32 + l]
                K[(3 * k + 0) * 48 + 3 * l + 1] = Kl[k * 96 + 48 + l]
                K[(3 * k + 1) * 48 + 3 * l + 0] = Kl[l * 96 + 48 + k]
                K[(3 * k + 0) * 48 + 3 * l + 2] = Kl[k * 96 + 64 + l]
                K[(3 * k + 2) * 48 + 3 * l + 0] = Kl[l * 96 + 64 + k]
                K[(3 * k + 1) * 48 + 3 * l + 2] = Kl[k * 96 + 80 + l]
                K[(3 * k + 2) * 48 + 3 * l + 1] = Kl[l * 96 + 80 + k]


cdef void _element_6x6(const double* e, const double* A, const double* wA, const double* B,
                     const double* wB, const double* P, int mode, double* U, double* Q, double* K) noexcept nogil:
    # One element. A[o][g][i] = d^o s_i/dp1^o at point g (B likewise along p2); w are the
    # Gauss weights times the Jacobian. mode 0: energy U; 1: force Q; 2: Q and tangent K.
    # All points are held as rows [slot][point] of 100 (point = g1·n2 + g2, padded
    # with the last point to whole batches of 4, weight 0), so that gathering q,
    # evaluating ∂W and scattering w ∂W are each one loop along a row, which the compiler
    # puts on vector lanes; the _lanes kernels take 4 points of these rows at a time.
    cdef double S[360]     # [o2][i][c][g2]: point forces contracted along p1
    cdef double Ax[1200]       # [o1][i][point]: A[o1][g1][i]
    cdef double Bx[1200]       # [o2][j][point]: B[o2][g2][j]
    cdef double Tx[3600]       # [o2][i][c][point]: Σ_j B[o2][g2][j] e[4i + j][c], e along p2
    cdef double qa[1500]       # [slot][point]: q
    cdef double ga[1500]       # [slot][point]: ∂W, then w ∂W
    cdef double Wa[100]
    cdef double wt[100]            # w at each point, 0 on the padding
    cdef double Px[100]            # one row of S before its sum along p1
    cdef int gi1[100]
    cdef int gi2[100]
    cdef double acc[12]
    cdef int npts = 6 * 6, npad, p0, pt, lane, r
    cdef double Hb[900]   # [slot][lane]: ∂²W at the points of a batch
    cdef double N[80]      # [d][k]: B = N ⊗ I3 at the current point
    cdef double HB[480]    # [d][pair][l], pairs (c, cc) with c <= cc
    cdef double Kl[1536]   # [k][pair][l]: tangent with the shape index l innermost
    cdef double w, s, e0, e1, e2, e3
    cdef double h0, h1, h2, h3, h4  # HB's values, shared by a block of rows k
    cdef int o, i, j, c, g1, g2, d, k, l, idx
    npad = (npts + 3) // 4 * 4
    pt = 0
    for g1 in range(6):
        for g2 in range(6):
            gi1[pt] = g1
            gi2[pt] = g2
            wt[pt] = wA[g1] * wB[g2]
            pt += 1
    for pt in range(npts, npad):
        gi1[pt] = 6 - 1
        gi2[pt] = 6 - 1
        wt[pt] = 0.0
    # (copied row by row, the padding from the last point: an index table would make the
    # compiler gather, which costs more)
    for o in range(3):
        for i in range(4):
            r = o * 4 + i
            for g1 in range(6):
                s = A[(o * 6 + g1) * 4 + i]
                for g2 in range(6):
                    Ax[r * 100 + g1 * 6 + g2] = s
                    Bx[r * 100 + g1 * 6 + g2] = B[(o * 6 + g2) * 4 + i]
            for pt in range(npts, npad):
                Ax[r * 100 + pt] = Ax[r * 100 + npts - 1]
                Bx[r * 100 + pt] = Bx[r * 100 + npts - 1]
    # e contracted along p2 at every point, a row at a time (contracted at the n2 points of a
    # side and then copied along p1, a fifth of the force's time went in scalar stores)
    for o in range(3):
        for i in range(4):
            for c in range(3):
                r = (o * 4 + i) * 3 + c
                e0 = e[(4 * i) * 3 + c]
                e1 = e[(4 * i + 1) * 3 + c]
                e2 = e[(4 * i + 2) * 3 + c]
                e3 = e[(4 * i + 3) * 3 + c]
                for pt in range(npad):
                    Tx[r * 100 + pt] = (Bx[400 * o + pt] * e0 + Bx[400 * o + 100 + pt] * e1
                                                 + Bx[400 * o + 200 + pt] * e2
                                                 + Bx[400 * o + 300 + pt] * e3)
    # q at all points: slot 3·v + c of local vector v = (o1, o2) is Σ_i A[o1][g1][i] Tx[o2][i][c][point].
    for c in range(3):
        for pt in range(npad):
            qa[(0 + c) * 100 + pt] = (Ax[400 + pt] * Tx[(0 + c) * 100 + pt] + Ax[500 + pt] * Tx[(3 + c) * 100 + pt] + Ax[600 + pt] * Tx[(6 + c) * 100 + pt] + Ax[700 + pt] * Tx[(9 + c) * 100 + pt])
        for pt in range(npad):
            qa[(3 + c) * 100 + pt] = (Ax[0 + pt] * Tx[(12 + c) * 100 + pt] + Ax[100 + pt] * Tx[(15 + c) * 100 + pt] + Ax[200 + pt] * Tx[(18 + c) * 100 + pt] + Ax[300 + pt] * Tx[(21 + c) * 100 + pt])
        for pt in range(npad):
            qa[(6 + c) * 100 + pt] = (Ax[800 + pt] * Tx[(0 + c) * 100 + pt] + Ax[900 + pt] * Tx[(3 + c) * 100 + pt] + Ax[1000 + pt] * Tx[(6 + c) * 100 + pt] + Ax[1100 + pt] * Tx[(9 + c) * 100 + pt])
        for pt in range(npad):
            qa[(9 + c) * 100 + pt] = (Ax[400 + pt] * Tx[(12 + c) * 100 + pt] + Ax[500 + pt] * Tx[(15 + c) * 100 + pt] + Ax[600 + pt] * Tx[(18 + c) * 100 + pt] + Ax[700 + pt] * Tx[(21 + c) * 100 + pt])
        for pt in range(npad):
            qa[(12 + c) * 100 + pt] = (Ax[0 + pt] * Tx[(24 + c) * 100 + pt] + Ax[100 + pt] * Tx[(27 + c) * 100 + pt] + Ax[200 + pt] * Tx[(30 + c) * 100 + pt] + Ax[300 + pt] * Tx[(33 + c) * 100 + pt])
    if mode == 0:
        for p0 in range(0, npad, 4):
            _energy_density_lanes(&qa[p0], P, &Wa[p0])
        s = 0.0
        for pt in range(npad):
            s = s + wt[pt] * Wa[pt]
        U[0] = s
        return
    if mode == 1:
        for p0 in range(0, npad, 4):
            _energy_gradient_lanes(&qa[p0], P, &ga[p0])
    else:
        memset(Kl, 0, sizeof(Kl))
        for p0 in range(0, npad, 4):
            _energy_hessian_lanes(&qa[p0], P, &ga[p0], Hb)
            for lane in range(min(4, npts - p0)):
                pt = p0 + lane
                g1 = gi1[pt]
                g2 = gi2[pt]
                w = wt[pt]
                for i in range(4):
                    for j in range(4):
                        N[0 + 4 * i + j] = A[(1 * 6 + g1) * 4 + i] * B[(0 * 6 + g2) * 4 + j]
                        N[16 + 4 * i + j] = A[(0 * 6 + g1) * 4 + i] * B[(1 * 6 + g2) * 4 + j]
                        N[32 + 4 * i + j] = A[(2 * 6 + g1) * 4 + i] * B[(0 * 6 + g2) * 4 + j]
                        N[48 + 4 * i + j] = A[(1 * 6 + g1) * 4 + i] * B[(1 * 6 + g2) * 4 + j]
                        N[64 + 4 * i + j] = A[(0 * 6 + g1) * 4 + i] * B[(2 * 6 + g2) * 4 + j]
                # HB[d][pair][l] = w Σ_dd H[(d, c), (dd, cc)] N[dd][l] over the component pairs
                # c <= cc only: the tangent is symmetric, so K_(c,cc) = K_(cc,c)ᵀ.
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 0) * 16 + l] = w * (Hb[((3 * d + 0) * 15 + 0) * 4 + lane] * N[0 + l] + Hb[((3 * d + 0) * 15 + 3) * 4 + lane] * N[16 + l] + Hb[((3 * d + 0) * 15 + 6) * 4 + lane] * N[32 + l] + Hb[((3 * d + 0) * 15 + 9) * 4 + lane] * N[48 + l] + Hb[((3 * d + 0) * 15 + 12) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 1) * 16 + l] = w * (Hb[((3 * d + 1) * 15 + 1) * 4 + lane] * N[0 + l] + Hb[((3 * d + 1) * 15 + 4) * 4 + lane] * N[16 + l] + Hb[((3 * d + 1) * 15 + 7) * 4 + lane] * N[32 + l] + Hb[((3 * d + 1) * 15 + 10) * 4 + lane] * N[48 + l] + Hb[((3 * d + 1) * 15 + 13) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 2) * 16 + l] = w * (Hb[((3 * d + 2) * 15 + 2) * 4 + lane] * N[0 + l] + Hb[((3 * d + 2) * 15 + 5) * 4 + lane] * N[16 + l] + Hb[((3 * d + 2) * 15 + 8) * 4 + lane] * N[32 + l] + Hb[((3 * d + 2) * 15 + 11) * 4 + lane] * N[48 + l] + Hb[((3 * d + 2) * 15 + 14) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 3) * 16 + l] = w * (Hb[((3 * d + 0) * 15 + 1) * 4 + lane] * N[0 + l] + Hb[((3 * d + 0) * 15 + 4) * 4 + lane] * N[16 + l] + Hb[((3 * d + 0) * 15 + 7) * 4 + lane] * N[32 + l] + Hb[((3 * d + 0) * 15 + 10) * 4 + lane] * N[48 + l] + Hb[((3 * d + 0) * 15 + 13) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 4) * 16 + l] = w * (Hb[((3 * d + 0) * 15 + 2) * 4 + lane] * N[0 + l] + Hb[((3 * d + 0) * 15 + 5) * 4 + lane] * N[16 + l] + Hb[((3 * d + 0) * 15 + 8) * 4 + lane] * N[32 + l] + Hb[((3 * d + 0) * 15 + 11) * 4 + lane] * N[48 + l] + Hb[((3 * d + 0) * 15 + 14) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 5) * 16 + l] = w * (Hb[((3 * d + 1) * 15 + 2) * 4 + lane] * N[0 + l] + Hb[((3 * d + 1) * 15 + 5) * 4 + lane] * N[16 + l] + Hb[((3 * d + 1) * 15 + 8) * 4 + lane] * N[32 + l] + Hb[((3 * d + 1) * 15 + 11) * 4 + lane] * N[48 + l] + Hb[((3 * d + 1) * 15 + 14) * 4 + lane] * N[64 + l])
                # Kl[k][pair][l] += Σ_d N[d][k] HB[d][pair][l], 4 rows k at a time: each HB
                # value loaded serves 4 rows (a row at a time, the loads and stores of
                # Kl and HB outnumbered the multiply-adds, and bounded the loop).
                for k in range(0, 16, 4):
                    for idx in range(96):
                        h0 = HB[0 + idx]
                        h1 = HB[96 + idx]
                        h2 = HB[192 + idx]
                        h3 = HB[288 + idx]
                        h4 = HB[384 + idx]
                        Kl[(k + 0) * 96 + idx] += N[0 + k] * h0 + N[16 + k] * h1 + N[32 + k] * h2 + N[48 + k] * h3 + N[64 + k] * h4
                        Kl[(k + 1) * 96 + idx] += N[1 + k] * h0 + N[17 + k] * h1 + N[33 + k] * h2 + N[49 + k] * h3 + N[65 + k] * h4
                        Kl[(k + 2) * 96 + idx] += N[2 + k] * h0 + N[18 + k] * h1 + N[34 + k] * h2 + N[50 + k] * h3 + N[66 + k] * h4
                        Kl[(k + 3) * 96 + idx] += N[3 + k] * h0 + N[19 + k] * h1 + N[35 + k] * h2 + N[51 + k] * h3 + N[67 + k] * h4

    # w ∂W scattered back: S[o2][i][c][g2] = Σ_g1 Σ_(o1, o2) A[o1][g1][i] w ∂W[slot], one row at a
    # time along the points, then summed along p1.
    for r in range(15):
        for pt in range(npad):
            ga[r * 100 + pt] *= wt[pt]
    for i in range(4):
        for c in range(3):
            for pt in range(npad):
                Px[pt] = Ax[(4 + i) * 100 + pt] * ga[(0 + c) * 100 + pt] + Ax[(8 + i) * 100 + pt] * ga[(6 + c) * 100 + pt]
            r = ((0 + i) * 3 + c) * 10
            for g2 in range(6):
                S[r + g2] = Px[g2]
            for g1 in range(1, 6):      # (rows at a time: a sum down each column is a chain)
                for g2 in range(6):
                    S[r + g2] += Px[g1 * 6 + g2]
    for i in range(4):
        for c in range(3):
            for pt in range(npad):
                Px[pt] = Ax[(0 + i) * 100 + pt] * ga[(3 + c) * 100 + pt] + Ax[(4 + i) * 100 + pt] * ga[(9 + c) * 100 + pt]
            r = ((4 + i) * 3 + c) * 10
            for g2 in range(6):
                S[r + g2] = Px[g2]
            for g1 in range(1, 6):      # (rows at a time: a sum down each column is a chain)
                for g2 in range(6):
                    S[r + g2] += Px[g1 * 6 + g2]
    for i in range(4):
        for c in range(3):
            for pt in range(npad):
                Px[pt] = Ax[(0 + i) * 100 + pt] * ga[(12 + c) * 100 + pt]
            r = ((8 + i) * 3 + c) * 10
            for g2 in range(6):
                S[r + g2] = Px[g2]
            for g1 in range(1, 6):      # (rows at a time: a sum down each column is a chain)
                for g2 in range(6):
                    S[r + g2] += Px[g1 * 6 + g2]
    # Q = Σ_o,g2 B ⊗ S along p2: the twelve sums of one i side by side (a single running sum
    # is a chain of dependent additions, which left this short loop a third of the force's time)
    for i in range(4):
        for j in range(12):
            acc[j] = 0.0
        for o in range(3):
            for g2 in range(6):
                for j in range(4):
                    s = B[(o * 6 + g2) * 4 + j]
                    for c in range(3):
                        acc[3 * j + c] += s * S[((o * 4 + i) * 3 + c) * 10 + g2]
        for j in range(12):
            Q[12 * i + j] = acc[j]
    if mode == 2:
        for k in range(16):
            for l in range(16):
                K[(3 * k + 0) * 48 + 3 * l + 0] = Kl[k * 96 + 0 + l]
                K[(3 * k + 1) * 48 + 3 * l + 1] = Kl[k * 96 + 16 + l]
                K[(3 * k + 2) * 48 + 3 * l + 2] = Kl[k * 96 + 32 + l]
                K[(3 * k + 0) * 48 + 3 * l + 1] = Kl[k * 96 + 48 + l]
                K[(3 * k + 1) * 48 + 3 * l + 0] = Kl[l * 96 + 48 + k]
                K[(3 * k + 0) * 48 + 3 * l + 2] = Kl[k * 96 + 64 + l]
                K[(3 * k + 2) * 48 + 3 * l + 0] = Kl[l * 96 + 64 + k]
                K[(3 * k + 1) * 48 + 3 * l + 2] = Kl[k * 96 + 80 + l]
                K[(3 * k + 2) * 48 + 3 * l + 1] = Kl[l * 96 + 80 + k]


cdef void _element_7x7(const double* e, const double* A, const double* wA, const double* B,
                     const double* wB, const double* P, int mode, double* U, double* Q, double* K) noexcept nogil:
    # One element. A[o][g][i] = d^o s_i/dp1^o at point g (B likewise along p2); w are the
    # Gauss weights times the Jacobian. mode 0: energy U; 1: force Q; 2: Q and tangent K.
    # All points are held as rows [slot][point] of 100 (point = g1·n2 + g2, padded
    # with the last point to whole batches of 4, weight 0), so that gathering q,
    # evaluating ∂W and scattering w ∂W are each one loop along a row, which the compiler
    # puts on vector lanes; the _lanes kernels take 4 points of these rows at a time.
    cdef double S[360]     # [o2][i][c][g2]: point forces contracted along p1
    cdef double Ax[1200]       # [o1][i][point]: A[o1][g1][i]
    cdef double Bx[1200]       # [o2][j][point]: B[o2][g2][j]
    cdef double Tx[3600]       # [o2][i][c][point]: Σ_j B[o2][g2][j] e[4i + j][c], e along p2
    cdef double qa[1500]       # [slot][point]: q
    cdef double ga[1500]       # [slot][point]: ∂W, then w ∂W
    cdef double Wa[100]
    cdef double wt[100]            # w at each point, 0 on the padding
    cdef double Px[100]            # one row of S before its sum along p1
    cdef int gi1[100]
    cdef int gi2[100]
    cdef double acc[12]
    cdef int npts = 7 * 7, npad, p0, pt, lane, r
    cdef double Hb[900]   # [slot][lane]: ∂²W at the points of a batch
    cdef double N[80]      # [d][k]: B = N ⊗ I3 at the current point
    cdef double HB[480]    # [d][pair][l], pairs (c, cc) with c <= cc
    cdef double Kl[1536]   # [k][pair][l]: tangent with the shape index l innermost
    cdef double w, s, e0, e1, e2, e3
    cdef double h0, h1, h2, h3, h4  # HB's values, shared by a block of rows k
    cdef int o, i, j, c, g1, g2, d, k, l, idx
    npad = (npts + 3) // 4 * 4
    pt = 0
    for g1 in range(7):
        for g2 in range(7):
            gi1[pt] = g1
            gi2[pt] = g2
            wt[pt] = wA[g1] * wB[g2]
            pt += 1
    for pt in range(npts, npad):
        gi1[pt] = 7 - 1
        gi2[pt] = 7 - 1
        wt[pt] = 0.0
    # (copied row by row, the padding from the last point: an index table would make the
    # compiler gather, which costs more)
    for o in range(3):
        for i in range(4):
            r = o * 4 + i
            for g1 in range(7):
                s = A[(o * 7 + g1) * 4 + i]
                for g2 in range(7):
                    Ax[r * 100 + g1 * 7 + g2] = s
                    Bx[r * 100 + g1 * 7 + g2] = B[(o * 7 + g2) * 4 + i]
            for pt in range(npts, npad):
                Ax[r * 100 + pt] = Ax[r * 100 + npts - 1]
                Bx[r * 100 + pt] = Bx[r * 100 + npts - 1]
    # e contracted along p2 at every point, a row at a time (contracted at the n2 points of a
    # side and then copied along p1, a fifth of the force's time went in scalar stores)
    for o in range(3):
        for i in range(4):
            for c in range(3):
                r = (o * 4 + i) * 3 + c
                e0 = e[(4 * i) * 3 + c]
                e1 = e[(4 * i + 1) * 3 + c]
                e2 = e[(4 * i + 2) * 3 + c]
                e3 = e[(4 * i + 3) * 3 + c]
                for pt in range(npad):
                    Tx[r * 100 + pt] = (Bx[400 * o + pt] * e0 + Bx[400 * o + 100 + pt] * e1
                                                 + Bx[400 * o + 200 + pt] * e2
                                                 + Bx[400 * o + 300 + pt] * e3)
    # q at all points: slot 3·v + c of local vector v = (o1, o2) is Σ_i A[o1][g1][i] Tx[o2][i][c][point].
    for c in range(3):
        for pt in range(npad):
            qa[(0 + c) * 100 + pt] = (Ax[400 + pt] * Tx[(0 + c) * 100 + pt] + Ax[500 + pt] * Tx[(3 + c) * 100 + pt] + Ax[600 + pt] * Tx[(6 + c) * 100 + pt] + Ax[700 + pt] * Tx[(9 + c) * 100 + pt])
        for pt in range(npad):
            qa[(3 + c) * 100 + pt] = (Ax[0 + pt] * Tx[(12 + c) * 100 + pt] + Ax[100 + pt] * Tx[(15 + c) * 100 + pt] + Ax[200 + pt] * Tx[(18 + c) * 100 + pt] + Ax[300 + pt] * Tx[(21 + c) * 100 + pt])
        for pt in range(npad):
            qa[(6 + c) * 100 + pt] = (Ax[800 + pt] * Tx[(0 + c) * 100 + pt] + Ax[900 + pt] * Tx[(3 + c) * 100 + pt] + Ax[1000 + pt] * Tx[(6 + c) * 100 + pt] + Ax[1100 + pt] * Tx[(9 + c) * 100 + pt])
        for pt in range(npad):
            qa[(9 + c) * 100 + pt] = (Ax[400 + pt] * Tx[(12 + c) * 100 + pt] + Ax[500 + pt] * Tx[(15 + c) * 100 + pt] + Ax[600 + pt] * Tx[(18 + c) * 100 + pt] + Ax[700 + pt] * Tx[(21 + c) * 100 + pt])
        for pt in range(npad):
            qa[(12 + c) * 100 + pt] = (Ax[0 + pt] * Tx[(24 + c) * 100 + pt] + Ax[100 + pt] * Tx[(27 + c) * 100 + pt] + Ax[200 + pt] * Tx[(30 + c) * 100 + pt] + Ax[300 + pt] * Tx[(33 + c) * 100 + pt])
    if mode == 0:
        for p0 in range(0, npad, 4):
            _energy_density_lanes(&qa[p0], P, &Wa[p0])
        s = 0.0
        for pt in range(npad):
            s = s + wt[pt] * Wa[pt]
        U[0] = s
        return
    if mode == 1:
        for p0 in range(0, npad, 4):
            _energy_gradient_lanes(&qa[p0], P, &ga[p0])
    else:
        memset(Kl, 0, sizeof(Kl))
        for p0 in range(0, npad, 4):
            _energy_hessian_lanes(&qa[p0], P, &ga[p0], Hb)
            for lane in range(min(4, npts - p0)):
                pt = p0 + lane
                g1 = gi1[pt]
                g2 = gi2[pt]
                w = wt[pt]
                for i in range(4):
                    for j in range(4):
                        N[0 + 4 * i + j] = A[(1 * 7 + g1) * 4 + i] * B[(0 * 7 + g2) * 4 + j]
                        N[16 + 4 * i + j] = A[(0 * 7 + g1) * 4 + i] * B[(1 * 7 + g2) * 4 + j]
                        N[32 + 4 * i + j] = A[(2 * 7 + g1) * 4 + i] * B[(0 * 7 + g2) * 4 + j]
                        N[48 + 4 * i + j] = A[(1 * 7 + g1) * 4 + i] * B[(1 * 7 + g2) * 4 + j]
                        N[64 + 4 * i + j] = A[(0 * 7 + g1) * 4 + i] * B[(2 * 7 + g2) * 4 + j]
                # HB[d][pair][l] = w Σ_dd H[(d, c), (dd, cc)] N[dd][l] over the component pairs
                # c <= cc only: the tangent is symmetric, so K_(c,cc) = K_(cc,c)ᵀ.
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 0) * 16 + l] = w * (Hb[((3 * d + 0) * 15 + 0) * 4 + lane] * N[0 + l] + Hb[((3 * d + 0) * 15 + 3) * 4 + lane] * N[16 + l] + Hb[((3 * d + 0) * 15 + 6) * 4 + lane] * N[32 + l] + Hb[((3 * d + 0) * 15 + 9) * 4 + lane] * N[48 + l] + Hb[((3 * d + 0) * 15 + 12) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 1) * 16 + l] = w * (Hb[((3 * d + 1) * 15 + 1) * 4 + lane] * N[0 + l] + Hb[((3 * d + 1) * 15 + 4) * 4 + lane] * N[16 + l] + Hb[((3 * d + 1) * 15 + 7) * 4 + lane] * N[32 + l] + Hb[((3 * d + 1) * 15 + 10) * 4 + lane] * N[48 + l] + Hb[((3 * d + 1) * 15 + 13) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 2) * 16 + l] = w * (Hb[((3 * d + 2) * 15 + 2) * 4 + lane] * N[0 + l] + Hb[((3 * d + 2) * 15 + 5) * 4 + lane] * N[16 + l] + Hb[((3 * d + 2) * 15 + 8) * 4 + lane] * N[32 + l] + Hb[((3 * d + 2) * 15 + 11) * 4 + lane] * N[48 + l] + Hb[((3 * d + 2) * 15 + 14) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 3) * 16 + l] = w * (Hb[((3 * d + 0) * 15 + 1) * 4 + lane] * N[0 + l] + Hb[((3 * d + 0) * 15 + 4) * 4 + lane] * N[16 + l] + Hb[((3 * d + 0) * 15 + 7) * 4 + lane] * N[32 + l] + Hb[((3 * d + 0) * 15 + 10) * 4 + lane] * N[48 + l] + Hb[((3 * d + 0) * 15 + 13) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 4) * 16 + l] = w * (Hb[((3 * d + 0) * 15 + 2) * 4 + lane] * N[0 + l] + Hb[((3 * d + 0) * 15 + 5) * 4 + lane] * N[16 + l] + Hb[((3 * d + 0) * 15 + 8) * 4 + lane] * N[32 + l] + Hb[((3 * d + 0) * 15 + 11) * 4 + lane] * N[48 + l] + Hb[((3 * d + 0) * 15 + 14) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 5) * 16 + l] = w * (Hb[((3 * d + 1) * 15 + 2) * 4 + lane] * N[0 + l] + Hb[((3 * d + 1) * 15 + 5) * 4 + lane] * N[16 + l] + Hb[((3 * d + 1) * 15 + 8) * 4 + lane] * N[32 + l] + Hb[((3 * d + 1) * 15 + 11) * 4 + lane] * N[48 + l] + Hb[((3 * d + 1) * 15 + 14) * 4 + lane] * N[64 + l])
                # Kl[k][pair][l] += Σ_d N[d][k] HB[d][pair][l], 4 rows k at a time: each HB
                # value loaded serves 4 rows (a row at a time, the loads and stores of
                # Kl and HB outnumbered the multiply-adds, and bounded the loop).
                for k in range(0, 16, 4):
                    for idx in range(96):
                        h0 = HB[0 + idx]
                        h1 = HB[96 + idx]
                        h2 = HB[192 + idx]
                        h3 = HB[288 + idx]
                        h4 = HB[384 + idx]
                        Kl[(k + 0) * 96 + idx] += N[0 + k] * h0 + N[16 + k] * h1 + N[32 + k] * h2 + N[48 + k] * h3 + N[64 + k] * h4
                        Kl[(k + 1) * 96 + idx] += N[1 + k] * h0 + N[17 + k] * h1 + N[33 + k] * h2 + N[49 + k] * h3 + N[65 + k] * h4
                        Kl[(k + 2) * 96 + idx] += N[2 + k] * h0 + N[18 + k] * h1 + N[34 + k] * h2 + N[50 + k] * h3 + N[66 + k] * h4
                        Kl[(k + 3) * 96 + idx] += N[3 + k] * h0 + N[19 + k] * h1 + N[35 + k] * h2 + N[51 + k] * h3 + N[67 + k] * h4

    # w ∂W scattered back: S[o2][i][c][g2] = Σ_g1 Σ_(o1, o2) A[o1][g1][i] w ∂W[slot], one row at a
    # time along the points, then summed along p1.
    for r in range(15):
        for pt in range(npad):
            ga[r * 100 + pt] *= wt[pt]
    for i in range(4):
        for c in range(3):
            for pt in range(npad):
                Px[pt] = Ax[(4 + i) * 100 + pt] * ga[(0 + c) * 100 + pt] + Ax[(8 + i) * 100 + pt] * ga[(6 + c) * 100 + pt]
            r = ((0 + i) * 3 + c) * 10
            for g2 in range(7):
                S[r + g2] = Px[g2]
            for g1 in range(1, 7):      # (rows at a time: a sum down each column is a chain)
                for g2 in range(7):
                    S[r + g2] += Px[g1 * 7 + g2]
    for i in range(4):
        for c in range(3):
            for pt in range(npad):
                Px[pt] = Ax[(0 + i) * 100 + pt] * ga[(3 + c) * 100 + pt] + Ax[(4 + i) * 100 + pt] * ga[(9 + c) * 100 + pt]
            r = ((4 + i) * 3 + c) * 10
            for g2 in range(7):
                S[r + g2] = Px[g2]
            for g1 in range(1, 7):      # (rows at a time: a sum down each column is a chain)
                for g2 in range(7):
                    S[r + g2] += Px[g1 * 7 + g2]
    for i in range(4):
        for c in range(3):
            for pt in range(npad):
                Px[pt] = Ax[(0 + i) * 100 + pt] * ga[(12 + c) * 100 + pt]
            r = ((8 + i) * 3 + c) * 10
            for g2 in range(7):
                S[r + g2] = Px[g2]
            for g1 in range(1, 7):      # (rows at a time: a sum down each column is a chain)
                for g2 in range(7):
                    S[r + g2] += Px[g1 * 7 + g2]
    # Q = Σ_o,g2 B ⊗ S along p2: the twelve sums of one i side by side (a single running sum
    # is a chain of dependent additions, which left this short loop a third of the force's time)
    for i in range(4):
        for j in range(12):
            acc[j] = 0.0
        for o in range(3):
            for g2 in range(7):
                for j in range(4):
                    s = B[(o * 7 + g2) * 4 + j]
                    for c in range(3):
                        acc[3 * j + c] += s * S[((o * 4 + i) * 3 + c) * 10 + g2]
        for j in range(12):
            Q[12 * i + j] = acc[j]
    if mode == 2:
        for k in range(16):
            for l in range(16):
                K[(3 * k + 0) * 48 + 3 * l + 0] = Kl[k * 96 + 0 + l]
                K[(3 * k + 1) * 48 + 3 * l + 1] = Kl[k * 96 + 16 + l]
                K[(3 * k + 2) * 48 + 3 * l + 2] = Kl[k * 96 + 32 + l]
                K[(3 * k + 0) * 48 + 3 * l + 1] = Kl[k * 96 + 48 + l]
                K[(3 * k + 1) * 48 + 3 * l + 0] = Kl[l * 96 + 48 + k]
                K[(3 * k + 0) * 48 + 3 * l + 2] = Kl[k * 96 + 64 + l]
                K[(3 * k + 2) * 48 + 3 * l + 0] = Kl[l * 96 + 64 + k]
                K[(3 * k + 1) * 48 + 3 * l + 2] = Kl[k * 96 + 80 + l]
                K[(3 * k + 2) * 48 + 3 * l + 1] = Kl[l * 96 + 80 + k]


cdef void _element_8x8(const double* e, const double* A, const double* wA, const double* B,
                     const double* wB, const double* P, int mode, double* U, double* Q, double* K) noexcept nogil:
    # One element. A[o][g][i] = d^o s_i/dp1^o at point g (B likewise along p2); w are the
    # Gauss weights times the Jacobian. mode 0: energy U; 1: force Q; 2: Q and tangent K.
    # All points are held as rows [slot][point] of 100 (point = g1·n2 + g2, padded
    # with the last point to whole batches of 4, weight 0), so that gathering q,
    # evaluating ∂W and scattering w ∂W are each one loop along a row, which the compiler
    # puts on vector lanes; the _lanes kernels take 4 points of these rows at a time.
    cdef double S[360]     # [o2][i][c][g2]: point forces contracted along p1
    cdef double Ax[1200]       # [o1][i][point]: A[o1][g1][i]
    cdef double Bx[1200]       # [o2][j][point]: B[o2][g2][j]
    cdef double Tx[3600]       # [o2][i][c][point]: Σ_j B[o2][g2][j] e[4i + j][c], e along p2
    cdef double qa[1500]       # [slot][point]: q
    cdef double ga[1500]       # [slot][point]: ∂W, then w ∂W
    cdef double Wa[100]
    cdef double wt[100]            # w at each point, 0 on the padding
    cdef double Px[100]            # one row of S before its sum along p1
    cdef int gi1[100]
    cdef int gi2[100]
    cdef double acc[12]
    cdef int npts = 8 * 8, npad, p0, pt, lane, r
    cdef double Hb[900]   # [slot][lane]: ∂²W at the points of a batch
    cdef double N[80]      # [d][k]: B = N ⊗ I3 at the current point
    cdef double HB[480]    # [d][pair][l], pairs (c, cc) with c <= cc
    cdef double Kl[1536]   # [k][pair][l]: tangent with the shape index l innermost
    cdef double w, s, e0, e1, e2, e3
    cdef double h0, h1, h2, h3, h4  # HB's values, shared by a block of rows k
    cdef int o, i, j, c, g1, g2, d, k, l, idx
    npad = (npts + 3) // 4 * 4
    pt = 0
    for g1 in range(8):
        for g2 in range(8):
            gi1[pt] = g1
            gi2[pt] = g2
            wt[pt] = wA[g1] * wB[g2]
            pt += 1
    for pt in range(npts, npad):
        gi1[pt] = 8 - 1
        gi2[pt] = 8 - 1
        wt[pt] = 0.0
    # (copied row by row, the padding from the last point: an index table would make the
    # compiler gather, which costs more)
    for o in range(3):
        for i in range(4):
            r = o * 4 + i
            for g1 in range(8):
                s = A[(o * 8 + g1) * 4 + i]
                for g2 in range(8):
                    Ax[r * 100 + g1 * 8 + g2] = s
                    Bx[r * 100 + g1 * 8 + g2] = B[(o * 8 + g2) * 4 + i]
            for pt in range(npts, npad):
                Ax[r * 100 + pt] = Ax[r * 100 + npts - 1]
                Bx[r * 100 + pt] = Bx[r * 100 + npts - 1]
    # e contracted along p2 at every point, a row at a time (contracted at the n2 points of a
    # side and then copied along p1, a fifth of the force's time went in scalar stores)
    for o in range(3):
        for i in range(4):
            for c in range(3):
                r = (o * 4 + i) * 3 + c
                e0 = e[(4 * i) * 3 + c]
                e1 = e[(4 * i + 1) * 3 + c]
                e2 = e[(4 * i + 2) * 3 + c]
                e3 = e[(4 * i + 3) * 3 + c]
                for pt in range(npad):
                    Tx[r * 100 + pt] = (Bx[400 * o + pt] * e0 + Bx[400 * o + 100 + pt] * e1
                                                 + Bx[400 * o + 200 + pt] * e2
                                                 + Bx[400 * o + 300 + pt] * e3)
    # q at all points: slot 3·v + c of local vector v = (o1, o2) is Σ_i A[o1][g1][i] Tx[o2][i][c][point].
    for c in range(3):
        for pt in range(npad):
            qa[(0 + c) * 100 + pt] = (Ax[400 + pt] * Tx[(0 + c) * 100 + pt] + Ax[500 + pt] * Tx[(3 + c) * 100 + pt] + Ax[600 + pt] * Tx[(6 + c) * 100 + pt] + Ax[700 + pt] * Tx[(9 + c) * 100 + pt])
        for pt in range(npad):
            qa[(3 + c) * 100 + pt] = (Ax[0 + pt] * Tx[(12 + c) * 100 + pt] + Ax[100 + pt] * Tx[(15 + c) * 100 + pt] + Ax[200 + pt] * Tx[(18 + c) * 100 + pt] + Ax[300 + pt] * Tx[(21 + c) * 100 + pt])
        for pt in range(npad):
            qa[(6 + c) * 100 + pt] = (Ax[800 + pt] * Tx[(0 + c) * 100 + pt] + Ax[900 + pt] * Tx[(3 + c) * 100 + pt] + Ax[1000 + pt] * Tx[(6 + c) * 100 + pt] + Ax[1100 + pt] * Tx[(9 + c) * 100 + pt])
        for pt in range(npad):
            qa[(9 + c) * 100 + pt] = (Ax[400 + pt] * Tx[(12 + c) * 100 + pt] + Ax[500 + pt] * Tx[(15 + c) * 100 + pt] + Ax[600 + pt] * Tx[(18 + c) * 100 + pt] + Ax[700 + pt] * Tx[(21 + c) * 100 + pt])
        for pt in range(npad):
            qa[(12 + c) * 100 + pt] = (Ax[0 + pt] * Tx[(24 + c) * 100 + pt] + Ax[100 + pt] * Tx[(27 + c) * 100 + pt] + Ax[200 + pt] * Tx[(30 + c) * 100 + pt] + Ax[300 + pt] * Tx[(33 + c) * 100 + pt])
    if mode == 0:
        for p0 in range(0, npad, 4):
            _energy_density_lanes(&qa[p0], P, &Wa[p0])
        s = 0.0
        for pt in range(npad):
            s = s + wt[pt] * Wa[pt]
        U[0] = s
        return
    if mode == 1:
        for p0 in range(0, npad, 4):
            _energy_gradient_lanes(&qa[p0], P, &ga[p0])
    else:
        memset(Kl, 0, sizeof(Kl))
        for p0 in range(0, npad, 4):
            _energy_hessian_lanes(&qa[p0], P, &ga[p0], Hb)
            for lane in range(min(4, npts - p0)):
                pt = p0 + lane
                g1 = gi1[pt]
                g2 = gi2[pt]
                w = wt[pt]
                for i in range(4):
                    for j in range(4):
                        N[0 + 4 * i + j] = A[(1 * 8 + g1) * 4 + i] * B[(0 * 8 + g2) * 4 + j]
                        N[16 + 4 * i + j] = A[(0 * 8 + g1) * 4 + i] * B[(1 * 8 + g2) * 4 + j]
                        N[32 + 4 * i + j] = A[(2 * 8 + g1) * 4 + i] * B[(0 * 8 + g2) * 4 + j]
                        N[48 + 4 * i + j] = A[(1 * 8 + g1) * 4 + i] * B[(1 * 8 + g2) * 4 + j]
                        N[64 + 4 * i + j] = A[(0 * 8 + g1) * 4 + i] * B[(2 * 8 + g2) * 4 + j]
                # HB[d][pair][l] = w Σ_dd H[(d, c), (dd, cc)] N[dd][l] over the component pairs
                # c <= cc only: the tangent is symmetric, so K_(c,cc) = K_(cc,c)ᵀ.
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 0) * 16 + l] = w * (Hb[((3 * d + 0) * 15 + 0) * 4 + lane] * N[0 + l] + Hb[((3 * d + 0) * 15 + 3) * 4 + lane] * N[16 + l] + Hb[((3 * d + 0) * 15 + 6) * 4 + lane] * N[32 + l] + Hb[((3 * d + 0) * 15 + 9) * 4 + lane] * N[48 + l] + Hb[((3 * d + 0) * 15 + 12) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 1) * 16 + l] = w * (Hb[((3 * d + 1) * 15 + 1) * 4 + lane] * N[0 + l] + Hb[((3 * d + 1) * 15 + 4) * 4 + lane] * N[16 + l] + Hb[((3 * d + 1) * 15 + 7) * 4 + lane] * N[32 + l] + Hb[((3 * d + 1) * 15 + 10) * 4 + lane] * N[48 + l] + Hb[((3 * d + 1) * 15 + 13) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 2) * 16 + l] = w * (Hb[((3 * d + 2) * 15 + 2) * 4 + lane] * N[0 + l] + Hb[((3 * d + 2) * 15 + 5) * 4 + lane] * N[16 + l] + Hb[((3 * d + 2) * 15 + 8) * 4 + lane] * N[32 + l] + Hb[((3 * d + 2) * 15 + 11) * 4 + lane] * N[48 + l] + Hb[((3 * d + 2) * 15 + 14) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 3) * 16 + l] = w * (Hb[((3 * d + 0) * 15 + 1) * 4 + lane] * N[0 + l] + Hb[((3 * d + 0) * 15 + 4) * 4 + lane] * N[16 + l] + Hb[((3 * d + 0) * 15 + 7) * 4 + lane] * N[32 + l] + Hb[((3 * d + 0) * 15 + 10) * 4 + lane] * N[48 + l] + Hb[((3 * d + 0) * 15 + 13) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 4) * 16 + l] = w * (Hb[((3 * d + 0) * 15 + 2) * 4 + lane] * N[0 + l] + Hb[((3 * d + 0) * 15 + 5) * 4 + lane] * N[16 + l] + Hb[((3 * d + 0) * 15 + 8) * 4 + lane] * N[32 + l] + Hb[((3 * d + 0) * 15 + 11) * 4 + lane] * N[48 + l] + Hb[((3 * d + 0) * 15 + 14) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 5) * 16 + l] = w * (Hb[((3 * d + 1) * 15 + 2) * 4 + lane] * N[0 + l] + Hb[((3 * d + 1) * 15 + 5) * 4 + lane] * N[16 + l] + Hb[((3 * d + 1) * 15 + 8) * 4 + lane] * N[32 + l] + Hb[((3 * d + 1) * 15 + 11) * 4 + lane] * N[48 + l] + Hb[((3 * d + 1) * 15 + 14) * 4 + lane] * N[64 + l])
                # Kl[k][pair][l] += Σ_d N[d][k] HB[d][pair][l], 4 rows k at a time: each HB
                # value loaded serves 4 rows (a row at a time, the loads and stores of
                # Kl and HB outnumbered the multiply-adds, and bounded the loop).
                for k in range(0, 16, 4):
                    for idx in range(96):
                        h0 = HB[0 + idx]
                        h1 = HB[96 + idx]
                        h2 = HB[192 + idx]
                        h3 = HB[288 + idx]
                        h4 = HB[384 + idx]
                        Kl[(k + 0) * 96 + idx] += N[0 + k] * h0 + N[16 + k] * h1 + N[32 + k] * h2 + N[48 + k] * h3 + N[64 + k] * h4
                        Kl[(k + 1) * 96 + idx] += N[1 + k] * h0 + N[17 + k] * h1 + N[33 + k] * h2 + N[49 + k] * h3 + N[65 + k] * h4
                        Kl[(k + 2) * 96 + idx] += N[2 + k] * h0 + N[18 + k] * h1 + N[34 + k] * h2 + N[50 + k] * h3 + N[66 + k] * h4
                        Kl[(k + 3) * 96 + idx] += N[3 + k] * h0 + N[19 + k] * h1 + N[35 + k] * h2 + N[51 + k] * h3 + N[67 + k] * h4

    # w ∂W scattered back: S[o2][i][c][g2] = Σ_g1 Σ_(o1, o2) A[o1][g1][i] w ∂W[slot], one row at a
    # time along the points, then summed along p1.
    for r in range(15):
        for pt in range(npad):
            ga[r * 100 + pt] *= wt[pt]
    for i in range(4):
        for c in range(3):
            for pt in range(npad):
                Px[pt] = Ax[(4 + i) * 100 + pt] * ga[(0 + c) * 100 + pt] + Ax[(8 + i) * 100 + pt] * ga[(6 + c) * 100 + pt]
            r = ((0 + i) * 3 + c) * 10
            for g2 in range(8):
                S[r + g2] = Px[g2]
            for g1 in range(1, 8):      # (rows at a time: a sum down each column is a chain)
                for g2 in range(8):
                    S[r + g2] += Px[g1 * 8 + g2]
    for i in range(4):
        for c in range(3):
            for pt in range(npad):
                Px[pt] = Ax[(0 + i) * 100 + pt] * ga[(3 + c) * 100 + pt] + Ax[(4 + i) * 100 + pt] * ga[(9 + c) * 100 + pt]
            r = ((4 + i) * 3 + c) * 10
            for g2 in range(8):
                S[r + g2] = Px[g2]
            for g1 in range(1, 8):      # (rows at a time: a sum down each column is a chain)
                for g2 in range(8):
                    S[r + g2] += Px[g1 * 8 + g2]
    for i in range(4):
        for c in range(3):
            for pt in range(npad):
                Px[pt] = Ax[(0 + i) * 100 + pt] * ga[(12 + c) * 100 + pt]
            r = ((8 + i) * 3 + c) * 10
            for g2 in range(8):
                S[r + g2] = Px[g2]
            for g1 in range(1, 8):      # (rows at a time: a sum down each column is a chain)
                for g2 in range(8):
                    S[r + g2] += Px[g1 * 8 + g2]
    # Q = Σ_o,g2 B ⊗ S along p2: the twelve sums of one i side by side (a single running sum
    # is a chain of dependent additions, which left this short loop a third of the force's time)
    for i in range(4):
        for j in range(12):
            acc[j] = 0.0
        for o in range(3):
            for g2 in range(8):
                for j in range(4):
                    s = B[(o * 8 + g2) * 4 + j]
                    for c in range(3):
                        acc[3 * j + c] += s * S[((o * 4 + i) * 3 + c) * 10 + g2]
        for j in range(12):
            Q[12 * i + j] = acc[j]
    if mode == 2:
        for k in range(16):
            for l in range(16):
                K[(3 * k + 0) * 48 + 3 * l + 0] = Kl[k * 96 + 0 + l]
                K[(3 * k + 1) * 48 + 3 * l + 1] = Kl[k * 96 + 16 + l]
                K[(3 * k + 2) * 48 + 3 * l + 2] = Kl[k * 96 + 32 + l]
                K[(3 * k + 0) * 48 + 3 * l + 1] = Kl[k * 96 + 48 + l]
                K[(3 * k + 1) * 48 + 3 * l + 0] = Kl[l * 96 + 48 + k]
                K[(3 * k + 0) * 48 + 3 * l + 2] = Kl[k * 96 + 64 + l]
                K[(3 * k + 2) * 48 + 3 * l + 0] = Kl[l * 96 + 64 + k]
                K[(3 * k + 1) * 48 + 3 * l + 2] = Kl[k * 96 + 80 + l]
                K[(3 * k + 2) * 48 + 3 * l + 1] = Kl[l * 96 + 80 + k]


cdef void _element_9x9(const double* e, const double* A, const double* wA, const double* B,
                     const double* wB, const double* P, int mode, double* U, double* Q, double* K) noexcept nogil:
    # One element. A[o][g][i] = d^o s_i/dp1^o at point g (B likewise along p2); w are the
    # Gauss weights times the Jacobian. mode 0: energy U; 1: force Q; 2: Q and tangent K.
    # All points are held as rows [slot][point] of 100 (point = g1·n2 + g2, padded
    # with the last point to whole batches of 4, weight 0), so that gathering q,
    # evaluating ∂W and scattering w ∂W are each one loop along a row, which the compiler
    # puts on vector lanes; the _lanes kernels take 4 points of these rows at a time.
    cdef double S[360]     # [o2][i][c][g2]: point forces contracted along p1
    cdef double Ax[1200]       # [o1][i][point]: A[o1][g1][i]
    cdef double Bx[1200]       # [o2][j][point]: B[o2][g2][j]
    cdef double Tx[3600]       # [o2][i][c][point]: Σ_j B[o2][g2][j] e[4i + j][c], e along p2
    cdef double qa[1500]       # [slot][point]: q
    cdef double ga[1500]       # [slot][point]: ∂W, then w ∂W
    cdef double Wa[100]
    cdef double wt[100]            # w at each point, 0 on the padding
    cdef double Px[100]            # one row of S before its sum along p1
    cdef int gi1[100]
    cdef int gi2[100]
    cdef double acc[12]
    cdef int npts = 9 * 9, npad, p0, pt, lane, r
    cdef double Hb[900]   # [slot][lane]: ∂²W at the points of a batch
    cdef double N[80]      # [d][k]: B = N ⊗ I3 at the current point
    cdef double HB[480]    # [d][pair][l], pairs (c, cc) with c <= cc
    cdef double Kl[1536]   # [k][pair][l]: tangent with the shape index l innermost
    cdef double w, s, e0, e1, e2, e3
    cdef double h0, h1, h2, h3, h4  # HB's values, shared by a block of rows k
    cdef int o, i, j, c, g1, g2, d, k, l, idx
    npad = (npts + 3) // 4 * 4
    pt = 0
    for g1 in range(9):
        for g2 in range(9):
            gi1[pt] = g1
            gi2[pt] = g2
            wt[pt] = wA[g1] * wB[g2]
            pt += 1
    for pt in range(npts, npad):
        gi1[pt] = 9 - 1
        gi2[pt] = 9 - 1
        wt[pt] = 0.0
    # (copied row by row, the padding from the last point: an index table would make the
    # compiler gather, which costs more)
    for o in range(3):
        for i in range(4):
            r = o * 4 + i
            for g1 in range(9):
                s = A[(o * 9 + g1) * 4 + i]
                for g2 in range(9):
                    Ax[r * 100 + g1 * 9 + g2] = s
                    Bx[r * 100 + g1 * 9 + g2] = B[(o * 9 + g2) * 4 + i]
            for pt in range(npts, npad):
                Ax[r * 100 + pt] = Ax[r * 100 + npts - 1]
                Bx[r * 100 + pt] = Bx[r * 100 + npts - 1]
    # e contracted along p2 at every point, a row at a time (contracted at the n2 points of a
    # side and then copied along p1, a fifth of the force's time went in scalar stores)
    for o in range(3):
        for i in range(4):
            for c in range(3):
                r = (o * 4 + i) * 3 + c
                e0 = e[(4 * i) * 3 + c]
                e1 = e[(4 * i + 1) * 3 + c]
                e2 = e[(4 * i + 2) * 3 + c]
                e3 = e[(4 * i + 3) * 3 + c]
                for pt in range(npad):
                    Tx[r * 100 + pt] = (Bx[400 * o + pt] * e0 + Bx[400 * o + 100 + pt] * e1
                                                 + Bx[400 * o + 200 + pt] * e2
                                                 + Bx[400 * o + 300 + pt] * e3)
    # q at all points: slot 3·v + c of local vector v = (o1, o2) is Σ_i A[o1][g1][i] Tx[o2][i][c][point].
    for c in range(3):
        for pt in range(npad):
            qa[(0 + c) * 100 + pt] = (Ax[400 + pt] * Tx[(0 + c) * 100 + pt] + Ax[500 + pt] * Tx[(3 + c) * 100 + pt] + Ax[600 + pt] * Tx[(6 + c) * 100 + pt] + Ax[700 + pt] * Tx[(9 + c) * 100 + pt])
        for pt in range(npad):
            qa[(3 + c) * 100 + pt] = (Ax[0 + pt] * Tx[(12 + c) * 100 + pt] + Ax[100 + pt] * Tx[(15 + c) * 100 + pt] + Ax[200 + pt] * Tx[(18 + c) * 100 + pt] + Ax[300 + pt] * Tx[(21 + c) * 100 + pt])
        for pt in range(npad):
            qa[(6 + c) * 100 + pt] = (Ax[800 + pt] * Tx[(0 + c) * 100 + pt] + Ax[900 + pt] * Tx[(3 + c) * 100 + pt] + Ax[1000 + pt] * Tx[(6 + c) * 100 + pt] + Ax[1100 + pt] * Tx[(9 + c) * 100 + pt])
        for pt in range(npad):
            qa[(9 + c) * 100 + pt] = (Ax[400 + pt] * Tx[(12 + c) * 100 + pt] + Ax[500 + pt] * Tx[(15 + c) * 100 + pt] + Ax[600 + pt] * Tx[(18 + c) * 100 + pt] + Ax[700 + pt] * Tx[(21 + c) * 100 + pt])
        for pt in range(npad):
            qa[(12 + c) * 100 + pt] = (Ax[0 + pt] * Tx[(24 + c) * 100 + pt] + Ax[100 + pt] * Tx[(27 + c) * 100 + pt] + Ax[200 + pt] * Tx[(30 + c) * 100 + pt] + Ax[300 + pt] * Tx[(33 + c) * 100 + pt])
    if mode == 0:
        for p0 in range(0, npad, 4):
            _energy_density_lanes(&qa[p0], P, &Wa[p0])
        s = 0.0
        for pt in range(npad):
            s = s + wt[pt] * Wa[pt]
        U[0] = s
        return
    if mode == 1:
        for p0 in range(0, npad, 4):
            _energy_gradient_lanes(&qa[p0], P, &ga[p0])
    else:
        memset(Kl, 0, sizeof(Kl))
        for p0 in range(0, npad, 4):
            _energy_hessian_lanes(&qa[p0], P, &ga[p0], Hb)
            for lane in range(min(4, npts - p0)):
                pt = p0 + lane
                g1 = gi1[pt]
                g2 = gi2[pt]
                w = wt[pt]
                for i in range(4):
                    for j in range(4):
                        N[0 + 4 * i + j] = A[(1 * 9 + g1) * 4 + i] * B[(0 * 9 + g2) * 4 + j]
                        N[16 + 4 * i + j] = A[(0 * 9 + g1) * 4 + i] * B[(1 * 9 + g2) * 4 + j]
                        N[32 + 4 * i + j] = A[(2 * 9 + g1) * 4 + i] * B[(0 * 9 + g2) * 4 + j]
                        N[48 + 4 * i + j] = A[(1 * 9 + g1) * 4 + i] * B[(1 * 9 + g2) * 4 + j]
                        N[64 + 4 * i + j] = A[(0 * 9 + g1) * 4 + i] * B[(2 * 9 + g2) * 4 + j]
                # HB[d][pair][l] = w Σ_dd H[(d, c), (dd, cc)] N[dd][l] over the component pairs
                # c <= cc only: the tangent is symmetric, so K_(c,cc) = K_(cc,c)ᵀ.
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 0) * 16 + l] = w * (Hb[((3 * d + 0) * 15 + 0) * 4 + lane] * N[0 + l] + Hb[((3 * d + 0) * 15 + 3) * 4 + lane] * N[16 + l] + Hb[((3 * d + 0) * 15 + 6) * 4 + lane] * N[32 + l] + Hb[((3 * d + 0) * 15 + 9) * 4 + lane] * N[48 + l] + Hb[((3 * d + 0) * 15 + 12) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 1) * 16 + l] = w * (Hb[((3 * d + 1) * 15 + 1) * 4 + lane] * N[0 + l] + Hb[((3 * d + 1) * 15 + 4) * 4 + lane] * N[16 + l] + Hb[((3 * d + 1) * 15 + 7) * 4 + lane] * N[32 + l] + Hb[((3 * d + 1) * 15 + 10) * 4 + lane] * N[48 + l] + Hb[((3 * d + 1) * 15 + 13) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 2) * 16 + l] = w * (Hb[((3 * d + 2) * 15 + 2) * 4 + lane] * N[0 + l] + Hb[((3 * d + 2) * 15 + 5) * 4 + lane] * N[16 + l] + Hb[((3 * d + 2) * 15 + 8) * 4 + lane] * N[32 + l] + Hb[((3 * d + 2) * 15 + 11) * 4 + lane] * N[48 + l] + Hb[((3 * d + 2) * 15 + 14) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 3) * 16 + l] = w * (Hb[((3 * d + 0) * 15 + 1) * 4 + lane] * N[0 + l] + Hb[((3 * d + 0) * 15 + 4) * 4 + lane] * N[16 + l] + Hb[((3 * d + 0) * 15 + 7) * 4 + lane] * N[32 + l] + Hb[((3 * d + 0) * 15 + 10) * 4 + lane] * N[48 + l] + Hb[((3 * d + 0) * 15 + 13) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 4) * 16 + l] = w * (Hb[((3 * d + 0) * 15 + 2) * 4 + lane] * N[0 + l] + Hb[((3 * d + 0) * 15 + 5) * 4 + lane] * N[16 + l] + Hb[((3 * d + 0) * 15 + 8) * 4 + lane] * N[32 + l] + Hb[((3 * d + 0) * 15 + 11) * 4 + lane] * N[48 + l] + Hb[((3 * d + 0) * 15 + 14) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 5) * 16 + l] = w * (Hb[((3 * d + 1) * 15 + 2) * 4 + lane] * N[0 + l] + Hb[((3 * d + 1) * 15 + 5) * 4 + lane] * N[16 + l] + Hb[((3 * d + 1) * 15 + 8) * 4 + lane] * N[32 + l] + Hb[((3 * d + 1) * 15 + 11) * 4 + lane] * N[48 + l] + Hb[((3 * d + 1) * 15 + 14) * 4 + lane] * N[64 + l])
                # Kl[k][pair][l] += Σ_d N[d][k] HB[d][pair][l], 4 rows k at a time: each HB
                # value loaded serves 4 rows (a row at a time, the loads and stores of
                # Kl and HB outnumbered the multiply-adds, and bounded the loop).
                for k in range(0, 16, 4):
                    for idx in range(96):
                        h0 = HB[0 + idx]
                        h1 = HB[96 + idx]
                        h2 = HB[192 + idx]
                        h3 = HB[288 + idx]
                        h4 = HB[384 + idx]
                        Kl[(k + 0) * 96 + idx] += N[0 + k] * h0 + N[16 + k] * h1 + N[32 + k] * h2 + N[48 + k] * h3 + N[64 + k] * h4
                        Kl[(k + 1) * 96 + idx] += N[1 + k] * h0 + N[17 + k] * h1 + N[33 + k] * h2 + N[49 + k] * h3 + N[65 + k] * h4
                        Kl[(k + 2) * 96 + idx] += N[2 + k] * h0 + N[18 + k] * h1 + N[34 + k] * h2 + N[50 + k] * h3 + N[66 + k] * h4
                        Kl[(k + 3) * 96 + idx] += N[3 + k] * h0 + N[19 + k] * h1 + N[35 + k] * h2 + N[51 + k] * h3 + N[67 + k] * h4

    # w ∂W scattered back: S[o2][i][c][g2] = Σ_g1 Σ_(o1, o2) A[o1][g1][i] w ∂W[slot], one row at a
    # time along the points, then summed along p1.
    for r in range(15):
        for pt in range(npad):
            ga[r * 100 + pt] *= wt[pt]
    for i in range(4):
        for c in range(3):
            for pt in range(npad):
                Px[pt] = Ax[(4 + i) * 100 + pt] * ga[(0 + c) * 100 + pt] + Ax[(8 + i) * 100 + pt] * ga[(6 + c) * 100 + pt]
            r = ((0 + i) * 3 + c) * 10
            for g2 in range(9):
                S[r + g2] = Px[g2]
            for g1 in range(1, 9):      # (rows at a time: a sum down each column is a chain)
                for g2 in range(9):
                    S[r + g2] += Px[g1 * 9 + g2]
    for i in range(4):
        for c in range(3):
            for pt in range(npad):
                Px[pt] = Ax[(0 + i) * 100 + pt] * ga[(3 + c) * 100 + pt] + Ax[(4 + i) * 100 + pt] * ga[(9 + c) * 100 + pt]
            r = ((4 + i) * 3 + c) * 10
            for g2 in range(9):
                S[r + g2] = Px[g2]
            for g1 in range(1, 9):      # (rows at a time: a sum down each column is a chain)
                for g2 in range(9):
                    S[r + g2] += Px[g1 * 9 + g2]
    for i in range(4):
        for c in range(3):
            for pt in range(npad):
                Px[pt] = Ax[(0 + i) * 100 + pt] * ga[(12 + c) * 100 + pt]
            r = ((8 + i) * 3 + c) * 10
            for g2 in range(9):
                S[r + g2] = Px[g2]
            for g1 in range(1, 9):      # (rows at a time: a sum down each column is a chain)
                for g2 in range(9):
                    S[r + g2] += Px[g1 * 9 + g2]
    # Q = Σ_o,g2 B ⊗ S along p2: the twelve sums of one i side by side (a single running sum
    # is a chain of dependent additions, which left this short loop a third of the force's time)
    for i in range(4):
        for j in range(12):
            acc[j] = 0.0
        for o in range(3):
            for g2 in range(9):
                for j in range(4):
                    s = B[(o * 9 + g2) * 4 + j]
                    for c in range(3):
                        acc[3 * j + c] += s * S[((o * 4 + i) * 3 + c) * 10 + g2]
        for j in range(12):
            Q[12 * i + j] = acc[j]
    if mode == 2:
        for k in range(16):
            for l in range(16):
                K[(3 * k + 0) * 48 + 3 * l + 0] = Kl[k * 96 + 0 + l]
                K[(3 * k + 1) * 48 + 3 * l + 1] = Kl[k * 96 + 16 + l]
                K[(3 * k + 2) * 48 + 3 * l + 2] = Kl[k * 96 + 32 + l]
                K[(3 * k + 0) * 48 + 3 * l + 1] = Kl[k * 96 + 48 + l]
                K[(3 * k + 1) * 48 + 3 * l + 0] = Kl[l * 96 + 48 + k]
                K[(3 * k + 0) * 48 + 3 * l + 2] = Kl[k * 96 + 64 + l]
                K[(3 * k + 2) * 48 + 3 * l + 0] = Kl[l * 96 + 64 + k]
                K[(3 * k + 1) * 48 + 3 * l + 2] = Kl[k * 96 + 80 + l]
                K[(3 * k + 2) * 48 + 3 * l + 1] = Kl[l * 96 + 80 + k]


cdef void _element_10x10(const double* e, const double* A, const double* wA, const double* B,
                     const double* wB, const double* P, int mode, double* U, double* Q, double* K) noexcept nogil:
    # One element. A[o][g][i] = d^o s_i/dp1^o at point g (B likewise along p2); w are the
    # Gauss weights times the Jacobian. mode 0: energy U; 1: force Q; 2: Q and tangent K.
    # All points are held as rows [slot][point] of 100 (point = g1·n2 + g2, padded
    # with the last point to whole batches of 4, weight 0), so that gathering q,
    # evaluating ∂W and scattering w ∂W are each one loop along a row, which the compiler
    # puts on vector lanes; the _lanes kernels take 4 points of these rows at a time.
    cdef double S[360]     # [o2][i][c][g2]: point forces contracted along p1
    cdef double Ax[1200]       # [o1][i][point]: A[o1][g1][i]
    cdef double Bx[1200]       # [o2][j][point]: B[o2][g2][j]
    cdef double Tx[3600]       # [o2][i][c][point]: Σ_j B[o2][g2][j] e[4i + j][c], e along p2
    cdef double qa[1500]       # [slot][point]: q
    cdef double ga[1500]       # [slot][point]: ∂W, then w ∂W
    cdef double Wa[100]
    cdef double wt[100]            # w at each point, 0 on the padding
    cdef double Px[100]            # one row of S before its sum along p1
    cdef int gi1[100]
    cdef int gi2[100]
    cdef double acc[12]
    cdef int npts = 10 * 10, npad, p0, pt, lane, r
    cdef double Hb[900]   # [slot][lane]: ∂²W at the points of a batch
    cdef double N[80]      # [d][k]: B = N ⊗ I3 at the current point
    cdef double HB[480]    # [d][pair][l], pairs (c, cc) with c <= cc
    cdef double Kl[1536]   # [k][pair][l]: tangent with the shape index l innermost
    cdef double w, s, e0, e1, e2, e3
    cdef double h0, h1, h2, h3, h4  # HB's values, shared by a block of rows k
    cdef int o, i, j, c, g1, g2, d, k, l, idx
    npad = (npts + 3) // 4 * 4
    pt = 0
    for g1 in range(10):
        for g2 in range(10):
            gi1[pt] = g1
            gi2[pt] = g2
            wt[pt] = wA[g1] * wB[g2]
            pt += 1
    for pt in range(npts, npad):
        gi1[pt] = 10 - 1
        gi2[pt] = 10 - 1
        wt[pt] = 0.0
    # (copied row by row, the padding from the last point: an index table would make the
    # compiler gather, which costs more)
    for o in range(3):
        for i in range(4):
            r = o * 4 + i
            for g1 in range(10):
                s = A[(o * 10 + g1) * 4 + i]
                for g2 in range(10):
                    Ax[r * 100 + g1 * 10 + g2] = s
                    Bx[r * 100 + g1 * 10 + g2] = B[(o * 10 + g2) * 4 + i]
            for pt in range(npts, npad):
                Ax[r * 100 + pt] = Ax[r * 100 + npts - 1]
                Bx[r * 100 + pt] = Bx[r * 100 + npts - 1]
    # e contracted along p2 at every point, a row at a time (contracted at the n2 points of a
    # side and then copied along p1, a fifth of the force's time went in scalar stores)
    for o in range(3):
        for i in range(4):
            for c in range(3):
                r = (o * 4 + i) * 3 + c
                e0 = e[(4 * i) * 3 + c]
                e1 = e[(4 * i + 1) * 3 + c]
                e2 = e[(4 * i + 2) * 3 + c]
                e3 = e[(4 * i + 3) * 3 + c]
                for pt in range(npad):
                    Tx[r * 100 + pt] = (Bx[400 * o + pt] * e0 + Bx[400 * o + 100 + pt] * e1
                                                 + Bx[400 * o + 200 + pt] * e2
                                                 + Bx[400 * o + 300 + pt] * e3)
    # q at all points: slot 3·v + c of local vector v = (o1, o2) is Σ_i A[o1][g1][i] Tx[o2][i][c][point].
    for c in range(3):
        for pt in range(npad):
            qa[(0 + c) * 100 + pt] = (Ax[400 + pt] * Tx[(0 + c) * 100 + pt] + Ax[500 + pt] * Tx[(3 + c) * 100 + pt] + Ax[600 + pt] * Tx[(6 + c) * 100 + pt] + Ax[700 + pt] * Tx[(9 + c) * 100 + pt])
        for pt in range(npad):
            qa[(3 + c) * 100 + pt] = (Ax[0 + pt] * Tx[(12 + c) * 100 + pt] + Ax[100 + pt] * Tx[(15 + c) * 100 + pt] + Ax[200 + pt] * Tx[(18 + c) * 100 + pt] + Ax[300 + pt] * Tx[(21 + c) * 100 + pt])
        for pt in range(npad):
            qa[(6 + c) * 100 + pt] = (Ax[800 + pt] * Tx[(0 + c) * 100 + pt] + Ax[900 + pt] * Tx[(3 + c) * 100 + pt] + Ax[1000 + pt] * Tx[(6 + c) * 100 + pt] + Ax[1100 + pt] * Tx[(9 + c) * 100 + pt])
        for pt in range(npad):
            qa[(9 + c) * 100 + pt] = (Ax[400 + pt] * Tx[(12 + c) * 100 + pt] + Ax[500 + pt] * Tx[(15 + c) * 100 + pt] + Ax[600 + pt] * Tx[(18 + c) * 100 + pt] + Ax[700 + pt] * Tx[(21 + c) * 100 + pt])
        for pt in range(npad):
            qa[(12 + c) * 100 + pt] = (Ax[0 + pt] * Tx[(24 + c) * 100 + pt] + Ax[100 + pt] * Tx[(27 + c) * 100 + pt] + Ax[200 + pt] * Tx[(30 + c) * 100 + pt] + Ax[300 + pt] * Tx[(33 + c) * 100 + pt])
    if mode == 0:
        for p0 in range(0, npad, 4):
            _energy_density_lanes(&qa[p0], P, &Wa[p0])
        s = 0.0
        for pt in range(npad):
            s = s + wt[pt] * Wa[pt]
        U[0] = s
        return
    if mode == 1:
        for p0 in range(0, npad, 4):
            _energy_gradient_lanes(&qa[p0], P, &ga[p0])
    else:
        memset(Kl, 0, sizeof(Kl))
        for p0 in range(0, npad, 4):
            _energy_hessian_lanes(&qa[p0], P, &ga[p0], Hb)
            for lane in range(min(4, npts - p0)):
                pt = p0 + lane
                g1 = gi1[pt]
                g2 = gi2[pt]
                w = wt[pt]
                for i in range(4):
                    for j in range(4):
                        N[0 + 4 * i + j] = A[(1 * 10 + g1) * 4 + i] * B[(0 * 10 + g2) * 4 + j]
                        N[16 + 4 * i + j] = A[(0 * 10 + g1) * 4 + i] * B[(1 * 10 + g2) * 4 + j]
                        N[32 + 4 * i + j] = A[(2 * 10 + g1) * 4 + i] * B[(0 * 10 + g2) * 4 + j]
                        N[48 + 4 * i + j] = A[(1 * 10 + g1) * 4 + i] * B[(1 * 10 + g2) * 4 + j]
                        N[64 + 4 * i + j] = A[(0 * 10 + g1) * 4 + i] * B[(2 * 10 + g2) * 4 + j]
                # HB[d][pair][l] = w Σ_dd H[(d, c), (dd, cc)] N[dd][l] over the component pairs
                # c <= cc only: the tangent is symmetric, so K_(c,cc) = K_(cc,c)ᵀ.
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 0) * 16 + l] = w * (Hb[((3 * d + 0) * 15 + 0) * 4 + lane] * N[0 + l] + Hb[((3 * d + 0) * 15 + 3) * 4 + lane] * N[16 + l] + Hb[((3 * d + 0) * 15 + 6) * 4 + lane] * N[32 + l] + Hb[((3 * d + 0) * 15 + 9) * 4 + lane] * N[48 + l] + Hb[((3 * d + 0) * 15 + 12) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 1) * 16 + l] = w * (Hb[((3 * d + 1) * 15 + 1) * 4 + lane] * N[0 + l] + Hb[((3 * d + 1) * 15 + 4) * 4 + lane] * N[16 + l] + Hb[((3 * d + 1) * 15 + 7) * 4 + lane] * N[32 + l] + Hb[((3 * d + 1) * 15 + 10) * 4 + lane] * N[48 + l] + Hb[((3 * d + 1) * 15 + 13) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 2) * 16 + l] = w * (Hb[((3 * d + 2) * 15 + 2) * 4 + lane] * N[0 + l] + Hb[((3 * d + 2) * 15 + 5) * 4 + lane] * N[16 + l] + Hb[((3 * d + 2) * 15 + 8) * 4 + lane] * N[32 + l] + Hb[((3 * d + 2) * 15 + 11) * 4 + lane] * N[48 + l] + Hb[((3 * d + 2) * 15 + 14) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 3) * 16 + l] = w * (Hb[((3 * d + 0) * 15 + 1) * 4 + lane] * N[0 + l] + Hb[((3 * d + 0) * 15 + 4) * 4 + lane] * N[16 + l] + Hb[((3 * d + 0) * 15 + 7) * 4 + lane] * N[32 + l] + Hb[((3 * d + 0) * 15 + 10) * 4 + lane] * N[48 + l] + Hb[((3 * d + 0) * 15 + 13) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 4) * 16 + l] = w * (Hb[((3 * d + 0) * 15 + 2) * 4 + lane] * N[0 + l] + Hb[((3 * d + 0) * 15 + 5) * 4 + lane] * N[16 + l] + Hb[((3 * d + 0) * 15 + 8) * 4 + lane] * N[32 + l] + Hb[((3 * d + 0) * 15 + 11) * 4 + lane] * N[48 + l] + Hb[((3 * d + 0) * 15 + 14) * 4 + lane] * N[64 + l])
                for d in range(5):
                    for l in range(16):
                        HB[(d * 6 + 5) * 16 + l] = w * (Hb[((3 * d + 1) * 15 + 2) * 4 + lane] * N[0 + l] + Hb[((3 * d + 1) * 15 + 5) * 4 + lane] * N[16 + l] + Hb[((3 * d + 1) * 15 + 8) * 4 + lane] * N[32 + l] + Hb[((3 * d + 1) * 15 + 11) * 4 + lane] * N[48 + l] + Hb[((3 * d + 1) * 15 + 14) * 4 + lane] * N[64 + l])
                # Kl[k][pair][l] += Σ_d N[d][k] HB[d][pair][l], 4 rows k at a time: each HB
                # value loaded serves 4 rows (a row at a time, the loads and stores of
                # Kl and HB outnumbered the multiply-adds, and bounded the loop).
                for k in range(0, 16, 4):
                    for idx in range(96):
                        h0 = HB[0 + idx]
                        h1 = HB[96 + idx]
                        h2 = HB[192 + idx]
                        h3 = HB[288 + idx]
                        h4 = HB[384 + idx]
                        Kl[(k + 0) * 96 + idx] += N[0 + k] * h0 + N[16 + k] * h1 + N[32 + k] * h2 + N[48 + k] * h3 + N[64 + k] * h4
                        Kl[(k + 1) * 96 + idx] += N[1 + k] * h0 + N[17 + k] * h1 + N[33 + k] * h2 + N[49 + k] * h3 + N[65 + k] * h4
                        Kl[(k + 2) * 96 + idx] += N[2 + k] * h0 + N[18 + k] * h1 + N[34 + k] * h2 + N[50 + k] * h3 + N[66 + k] * h4
                        Kl[(k + 3) * 96 + idx] += N[3 + k] * h0 + N[19 + k] * h1 + N[35 + k] * h2 + N[51 + k] * h3 + N[67 + k] * h4

    # w ∂W scattered back: S[o2][i][c][g2] = Σ_g1 Σ_(o1, o2) A[o1][g1][i] w ∂W[slot], one row at a
    # time along the points, then summed along p1.
    for r in range(15):
        for pt in range(npad):
            ga[r * 100 + pt] *= wt[pt]
    for i in range(4):
        for c in range(3):
            for pt in range(npad):
                Px[pt] = Ax[(4 + i) * 100 + pt] * ga[(0 + c) * 100 + pt] + Ax[(8 + i) * 100 + pt] * ga[(6 + c) * 100 + pt]
            r = ((0 + i) * 3 + c) * 10
            for g2 in range(10):
                S[r + g2] = Px[g2]
            for g1 in range(1, 10):      # (rows at a time: a sum down each column is a chain)
                for g2 in range(10):
                    S[r + g2] += Px[g1 * 10 + g2]
    for i in range(4):
        for c in range(3):
            for pt in range(npad):
                Px[pt] = Ax[(0 + i) * 100 + pt] * ga[(3 + c) * 100 + pt] + Ax[(4 + i) * 100 + pt] * ga[(9 + c) * 100 + pt]
            r = ((4 + i) * 3 + c) * 10
            for g2 in range(10):
                S[r + g2] = Px[g2]
            for g1 in range(1, 10):      # (rows at a time: a sum down each column is a chain)
                for g2 in range(10):
                    S[r + g2] += Px[g1 * 10 + g2]
    for i in range(4):
        for c in range(3):
            for pt in range(npad):
                Px[pt] = Ax[(0 + i) * 100 + pt] * ga[(12 + c) * 100 + pt]
            r = ((8 + i) * 3 + c) * 10
            for g2 in range(10):
                S[r + g2] = Px[g2]
            for g1 in range(1, 10):      # (rows at a time: a sum down each column is a chain)
                for g2 in range(10):
                    S[r + g2] += Px[g1 * 10 + g2]
    # Q = Σ_o,g2 B ⊗ S along p2: the twelve sums of one i side by side (a single running sum
    # is a chain of dependent additions, which left this short loop a third of the force's time)
    for i in range(4):
        for j in range(12):
            acc[j] = 0.0
        for o in range(3):
            for g2 in range(10):
                for j in range(4):
                    s = B[(o * 10 + g2) * 4 + j]
                    for c in range(3):
                        acc[3 * j + c] += s * S[((o * 4 + i) * 3 + c) * 10 + g2]
        for j in range(12):
            Q[12 * i + j] = acc[j]
    if mode == 2:
        for k in range(16):
            for l in range(16):
                K[(3 * k + 0) * 48 + 3 * l + 0] = Kl[k * 96 + 0 + l]
                K[(3 * k + 1) * 48 + 3 * l + 1] = Kl[k * 96 + 16 + l]
                K[(3 * k + 2) * 48 + 3 * l + 2] = Kl[k * 96 + 32 + l]
                K[(3 * k + 0) * 48 + 3 * l + 1] = Kl[k * 96 + 48 + l]
                K[(3 * k + 1) * 48 + 3 * l + 0] = Kl[l * 96 + 48 + k]
                K[(3 * k + 0) * 48 + 3 * l + 2] = Kl[k * 96 + 64 + l]
                K[(3 * k + 2) * 48 + 3 * l + 0] = Kl[l * 96 + 64 + k]
                K[(3 * k + 1) * 48 + 3 * l + 2] = Kl[k * 96 + 80 + l]
                K[(3 * k + 2) * 48 + 3 * l + 1] = Kl[l * 96 + 80 + k]



cdef void _element(const double* e, const double* A, const double* wA, int n1,
                   const double* B, const double* wB, int n2, const double* P, int mode,
                   double* U, double* Q, double* K) noexcept nogil:
    # One element (see element_body), through the loop compiled for its rule where there is one.
    if n1 == 5 and n2 == 5:
        _element_5x5(e, A, wA, B, wB, P, mode, U, Q, K)
        return
    if n1 == 4 and n2 == 4:
        _element_4x4(e, A, wA, B, wB, P, mode, U, Q, K)
        return
    if n1 == 2 and n2 == 2:
        _element_2x2(e, A, wA, B, wB, P, mode, U, Q, K)
        return
    if n1 == 3 and n2 == 3:
        _element_3x3(e, A, wA, B, wB, P, mode, U, Q, K)
        return
    if n1 == 6 and n2 == 6:
        _element_6x6(e, A, wA, B, wB, P, mode, U, Q, K)
        return
    if n1 == 7 and n2 == 7:
        _element_7x7(e, A, wA, B, wB, P, mode, U, Q, K)
        return
    if n1 == 8 and n2 == 8:
        _element_8x8(e, A, wA, B, wB, P, mode, U, Q, K)
        return
    if n1 == 9 and n2 == 9:
        _element_9x9(e, A, wA, B, wB, P, mode, U, Q, K)
        return
    if n1 == 10 and n2 == 10:
        _element_10x10(e, A, wA, B, wB, P, mode, U, Q, K)
        return
    _element_any(e, A, wA, n1, B, wB, n2, P, mode, U, Q, K)


# The element loop and the pointwise kernels as C functions, for the compiled step (ancf.stepper)
# and the shape-checked Python wrappers (ancf.kernels).
ELEMENT_KERNEL = PyCapsule_New(<void*>_element, b"void (const double* e, const double* A, const double* wA, int n1, const double* B, const double* wB, int n2, const double* P, int mode, double* U, double* Q, double* K)", NULL)

ENERGY_DENSITY = PyCapsule_New(<void*>_energy_density, b"void (const double* q, const double* P, double* W)", NULL)

ENERGY_GRADIENT = PyCapsule_New(<void*>_energy_gradient, b"void (const double* q, const double* P, double* g)", NULL)

ENERGY_HESSIAN = PyCapsule_New(<void*>_energy_hessian, b"void (const double* q, const double* P, double* g, double* H)", NULL)

STRAIN_CURVATURE = PyCapsule_New(<void*>_strain_curvature, b"void (const double* q, double* out)", NULL)

HERMITE = PyCapsule_New(<void*>_hermite, b"void (double p, double l, double* out)", NULL)

RIGIDITIES = PyCapsule_New(<void*>_rigidities, b"void (double E11, double E22, double G12, double nu12, double h, double* out)", NULL)

MASS16 = PyCapsule_New(<void*>_mass16, b"void (double a, double b, double mu, double* M)", NULL)

LOAD16 = PyCapsule_New(<void*>_load16, b"void (double a, double b, double* out)", NULL)


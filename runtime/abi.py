"""The C signatures through which compiled runtime code (ancf.stepper, ancf.kernels) calls the
generated kernels. The templates name each kernel's PyCapsule by its signature (a pointwise
kernel's from its spec's arguments) and the caller asks for the capsule by the same name, so a
kernel and its caller cannot drift apart unnoticed."""
ELEMENT = ("void (const double* e, const double* A, const double* wA, int n1, const double* B, "
           "const double* wB, int n2, const double* P, int mode, double* U, double* Q, double* K)")
# plate_kernels: one point of the energy density, its derivatives and the strain measures
ENERGY_DENSITY = "void (const double* q, const double* P, double* W)"
ENERGY_GRADIENT = "void (const double* q, const double* P, double* g)"
ENERGY_HESSIAN = "void (const double* q, const double* P, double* g, double* H)"
STRAIN_CURVATURE = "void (const double* q, double* out)"
HERMITE = "void (double p, double l, double* out)"
RIGIDITIES = "void (double E11, double E22, double G12, double nu12, double h, double* out)"
MASS16 = "void (double a, double b, double mu, double* M)"
LOAD16 = "void (double a, double b, double* out)"
# multibody_kernels, each orientation alike (the kernels' names carry its suffix)
BODY_INERTIA = ("void (const double* p, const double* pd, const double* pdd, const double* J, "
                "double* F, double* Fq, double* Fv, double* Fa)")
BODY_FRAME = "void (const double* p, const double* pd, const double* J, double* A, double* T)"
JOINT = "void (const double* x, const double* c, double* phi, double* Jx)"
# what the templates render themselves (the element loop is written in the template)
SIGNATURES = {"element_signature": ELEMENT}

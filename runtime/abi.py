"""The C signatures through which compiled runtime code (ancf.stepper) calls the generated
kernels. The templates name each kernel's PyCapsule by its signature and the caller asks for
the capsule by the same name, so a kernel and its caller cannot drift apart unnoticed."""
ELEMENT = ("void (const double* e, const double* A, const double* wA, int n1, const double* B, "
           "const double* wB, int n2, const double* P, int mode, double* U, double* Q, double* K)")
BODY_INERTIA = ("void (const double* p, const double* pd, const double* pdd, const double* J, "
                "double* F, double* Fq, double* Fv, double* Fa)")
JOINT = "void (const double* x, const double* c, double* phi, double* Jx)"
SIGNATURES = {"element_signature": ELEMENT, "body_signature": BODY_INERTIA, "joint_signature": JOINT}

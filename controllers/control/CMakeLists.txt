# Small reusable control pieces (LQR, Riccati, PID, cubic trajectories, rate limiters): their own
# library below controllers/transient/, on the component layer only. CVODES integrates the
# finite-horizon Riccati ODE (CVODES, not CVODE, in every hhv library: the two export the same
# symbols, and controllers/transient needs CVODES's quadratures); SLICOT (SB02OD) solves the
# algebraic Riccati equation.
hhv_add_module(control DEPENDS hhv_core SUNDIALS::cvodes_shared SUNDIALS::nvecserial_shared
               SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared SLICOT::slicot)

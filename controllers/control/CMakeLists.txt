# Small reusable control pieces (LQR, Riccati, PID, cubic trajectories, rate limiters): their own
# library below controllers/transient/, on the component layer only. CVODE integrates the
# finite-horizon Riccati ODE; SLICOT (SB02OD) solves the algebraic Riccati equation.
hhv_add_module(control DEPENDS hhv_core SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
               SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared SLICOT::slicot)

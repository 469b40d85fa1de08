# Time-domain driveline simulation (the vibration networks with friction clutches as a hybrid system,
# integrated by CVODE with root finding) and the transient controllers of chapters 5 and 6.
hhv_add_module(transient DEPENDS hhv_control hhv_vibration hhv_plant hhv_core SUNDIALS::cvodes_shared
               SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared)

hhv_add_module(controllers DEPENDS hhv_plant hhv_core hhv_dp)

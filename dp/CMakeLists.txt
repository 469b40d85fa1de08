hhv_add_module(dp SUBDIRS problems DEPENDS hhv_plant hhv_core OpenMP::OpenMP_CXX)
